#include "trailercert/certificate_format.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <set>
#include <system_error>
#include <vector>

namespace trailercert::certificate {

std::string hex_float(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%a", value);
  return buffer;
}

nlohmann::json parse_strict(std::string_view text) {
  using nlohmann::json;
  if (text.size() > kMaxDocumentBytes) {
    throw FormatError("", "the document has " + std::to_string(text.size()) + " bytes; at most " +
                              std::to_string(kMaxDocumentBytes) + " are accepted");
  }
  // One set of keys per open object; the callback sees every key before its value.
  std::vector<std::set<std::string>> keys;
  const json::parser_callback_t callback = [&keys](int depth, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        if (depth >= kMaxDepth) {
          throw FormatError("", "nesting deeper than " + std::to_string(kMaxDepth) + " levels");
        }
        if (event == json::parse_event_t::object_start) keys.emplace_back();
        break;
      case json::parse_event_t::object_end:
        keys.pop_back();
        break;
      case json::parse_event_t::key:
        if (!keys.back().insert(parsed.get<std::string>()).second) {
          throw FormatError("", "duplicate key \"" + parsed.get<std::string>() + "\" in one object");
        }
        break;
      default:
        break;
    }
    return true;
  };
  try {
    return json::parse(text.begin(), text.end(), callback, /*allow_exceptions=*/true, /*ignore_comments=*/false);
  } catch (const json::exception& e) {
    throw FormatError("", std::string("not valid JSON: ") + e.what());
  }
}

void write_file_atomically(const std::string& path, const std::string& contents) {
  auto fail = [&path](const std::string& what, int err) {
    throw std::runtime_error("write_file_atomically: cannot " + what + " '" + path +
                             "': " + std::generic_category().message(err));
  };
  // A name unique within this process (counter) and across processes (pid); O_EXCL guards the rest.
  static std::atomic<unsigned> counter{0};
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    tmp = path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) fail("create a temporary file for", errno);
  }
  if (fd < 0) fail("create a temporary file for", EEXIST);
  auto abandon = [&](const std::string& what, int err) {
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    fail(what, err);
  };
  for (std::size_t done = 0; done < contents.size();) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) abandon("write", errno);
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) abandon("flush", errno);
  const int rc = ::close(fd);
  fd = -1;
  if (rc != 0) abandon("close", errno);
  if (::rename(tmp.c_str(), path.c_str()) != 0) abandon("replace", errno);
  // Make the rename durable too (best effort: failure here does not undo a complete write).
  const auto slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "."
                          : slash == 0               ? "/"
                                                     : path.substr(0, slash);
  if (const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace trailercert::certificate
