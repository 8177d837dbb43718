// Tests of trailercert::report: escaping, well-formed deterministic SVG, log and equal-aspect axes,
// range bars, the self-contained HTML document and the atomic file write.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "trailercert/report.hpp"

namespace fs = std::filesystem;
namespace rp = trailercert::report;

namespace {

// Checks that every start tag has its end tag in the right order; "<x/>" and HTML void elements
// close themselves; "<!DOCTYPE>", "<?xml?>" and comments are skipped.  Returns "" or the problem.
std::string tag_balance(const std::string& s) {
  static const std::vector<std::string> kVoid = {"meta", "br", "hr", "img", "link", "input"};
  std::vector<std::string> stack;
  for (std::size_t i = s.find('<'); i != std::string::npos; i = s.find('<', i + 1)) {
    const std::size_t end = s.find('>', i);
    if (end == std::string::npos) return "unterminated tag at " + std::to_string(i);
    const std::string tag = s.substr(i + 1, end - i - 1);
    if (tag.empty()) return "empty tag";
    if (tag[0] == '!' || tag[0] == '?') continue;
    if (tag.find('<') != std::string::npos) return "'<' inside a tag: " + tag;
    const bool closing = tag[0] == '/';
    const std::size_t b = closing ? 1 : 0;
    std::size_t e = b;
    while (e < tag.size() && (std::isalnum(static_cast<unsigned char>(tag[e])) || tag[e] == '-'))
      ++e;
    const std::string name = tag.substr(b, e - b);
    if (name.empty()) return "tag without a name: " + tag;
    if (closing) {
      if (stack.empty() || stack.back() != name) return "unexpected </" + name + ">";
      stack.pop_back();
    } else if (tag.back() != '/' && std::find(kVoid.begin(), kVoid.end(), name) == kVoid.end()) {
      stack.push_back(name);
    }
  }
  return stack.empty() ? "" : "unclosed <" + stack.back() + ">";
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// All points of all <polyline> elements.
std::vector<std::pair<double, double>> polyline_points(const std::string& svg) {
  std::vector<std::pair<double, double>> pts;
  for (std::size_t i = svg.find("<polyline points=\""); i != std::string::npos;
       i = svg.find("<polyline points=\"", i + 1)) {
    const std::size_t b = i + 18, e = svg.find('"', b);
    std::string list = svg.substr(b, e - b);
    std::replace(list.begin(), list.end(), ',', ' ');
    std::istringstream in(list);
    double x = 0.0, y = 0.0;
    while (in >> x >> y) pts.emplace_back(x, y);
  }
  return pts;
}

rp::LinePlot sample_plot() {
  rp::LinePlot p;
  p.title = "Errors <e_y> & \"theta\"";
  p.x_label = "s [m]";
  p.y_label = "error";
  rp::Series a{.label = "e_y < 0.1", .x = {}, .y = {}, .color = {}, .dashed = false};
  rp::Series b{.label = "O'Brien & co", .x = {}, .y = {}, .color = "#123456", .dashed = true};
  for (int i = 0; i < 50; ++i) {
    a.x.push_back(i * 0.5);
    a.y.push_back(std::sin(i * 0.2));
    b.x.push_back(i * 0.5);
    b.y.push_back(std::cos(i * 0.2));
  }
  a.y[10] = std::numeric_limits<double>::quiet_NaN();
  a.y[20] = std::numeric_limits<double>::infinity();
  b.x[30] = -std::numeric_limits<double>::infinity();
  p.series = {a, b};
  p.markers.push_back({0.0, 0.0, "start"});
  return p;
}

}  // namespace

TEST(Report, EscapeHtml) {
  EXPECT_EQ(rp::escape_html("a&b<c>d\"e'f"), "a&amp;b&lt;c&gt;d&quot;e&#39;f");
  EXPECT_EQ(rp::escape_html("plain text"), "plain text");
  EXPECT_EQ(rp::escape_html(std::string("x\x01y", 3)), "x?y");
}

TEST(Report, FormatNumber) {
  EXPECT_EQ(rp::format_number(0.1 + 0.2), "0.3");
  EXPECT_EQ(rp::format_number(1e-6), "1e-6");
  EXPECT_EQ(rp::format_number(1.5e7), "1.5e7");
  EXPECT_EQ(rp::format_number(-0.0), "0");
  EXPECT_EQ(rp::format_number(-3.0), "-3");
  EXPECT_EQ(rp::format_number(3.14159265, 3), "3.14");
  EXPECT_EQ(rp::format_number(std::nan("")), "NaN");
}

TEST(Report, LinePlotWellFormedEscapedFinite) {
  const std::string s = rp::svg(sample_plot());
  EXPECT_EQ(s.rfind("<svg", 0), 0u);
  EXPECT_EQ(tag_balance(s), "") << s;
  EXPECT_NE(s.find("Errors &lt;e_y&gt; &amp; &quot;theta&quot;"), std::string::npos);
  EXPECT_NE(s.find(">e_y &lt; 0.1<"), std::string::npos);  // legend labels, escaped
  EXPECT_NE(s.find(">O&#39;Brien &amp; co<"), std::string::npos);
  EXPECT_NE(s.find(">start<"), std::string::npos);
  EXPECT_NE(s.find("stroke-dasharray"), std::string::npos);
  EXPECT_EQ(lower(s).find("nan"), std::string::npos);
  EXPECT_EQ(lower(s).find("inf"), std::string::npos);
  EXPECT_GE(polyline_points(s).size(), 90u);
  // NaN/Inf break a line: series a has 3 runs, series b has 2.
  std::size_t polylines = 0;
  for (std::size_t i = s.find("<polyline"); i != std::string::npos; i = s.find("<polyline", i + 1))
    ++polylines;
  EXPECT_EQ(polylines, 5u);
  EXPECT_EQ(s, rp::svg(sample_plot()));  // deterministic
}

TEST(Report, LinePlotDegenerateData) {
  rp::LinePlot empty;
  empty.series.push_back({});
  const std::string e = rp::svg(empty);
  EXPECT_EQ(tag_balance(e), "");
  EXPECT_NE(e.find("no data"), std::string::npos);
  rp::LinePlot flat;
  flat.series.push_back(
      {.label = "const", .x = {1, 1, 1}, .y = {2, 2, 2}, .color = {}, .dashed = false});
  flat.log_y = true;
  for (bool log : {false, true}) {
    flat.log_y = log;
    const std::string f = rp::svg(flat);
    EXPECT_EQ(tag_balance(f), "");
    EXPECT_EQ(lower(f).find("nan"), std::string::npos);
    EXPECT_EQ(lower(f).find("inf"), std::string::npos);
  }
}

TEST(Report, LogAxisDecadeTicksAndSkippedNote) {
  rp::LinePlot p;
  p.log_y = true;
  p.title = "V";
  rp::Series v{.label = "V(x)", .x = {}, .y = {}, .color = {}, .dashed = false};
  for (int i = 0; i <= 80; ++i) {
    v.x.push_back(i);
    v.y.push_back(std::pow(10.0, 2.0 - i / 10.0));  // 1e2 .. 1e-6
  }
  v.y[5] = 0.0;
  v.y[6] = -1.0;
  p.series = {v};
  const std::string s = rp::svg(p);
  EXPECT_EQ(tag_balance(s), "");
  for (const char* label : {"1e-6", "1e-5", "1e-4", "0.001", "0.01", "0.1", "1", "10", "100"})
    EXPECT_NE(s.find(std::string(">") + label + "</text>"), std::string::npos) << label;
  EXPECT_NE(s.find("2 values &lt;= 0 skipped"), std::string::npos);
  // Equal decades are equally spaced in pixels.
  auto y_of = [&](const std::string& label) {
    const std::size_t t = s.rfind("<text", s.find(">" + label + "</text>"));
    const std::size_t b = s.find("y=\"", t) + 3;
    return std::stod(s.substr(b, s.find('"', b) - b));
  };
  EXPECT_NEAR(y_of("1e-6") - y_of("1e-5"), y_of("1") - y_of("10"), 0.11);
}

TEST(Report, EqualAspectSquareAndRectangle) {
  for (double aspect : {1.0, 4.0, 0.25}) {
    rp::LinePlot p;
    p.equal_aspect = true;
    p.width = 640;
    p.height = 400;
    p.series.push_back({.label = "box",
                        .x = {0, aspect, aspect, 0, 0},
                        .y = {0, 0, 1, 1, 0},
                        .color = {},
                        .dashed = false});
    const auto pts = polyline_points(rp::svg(p));
    ASSERT_EQ(pts.size(), 5u);
    double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
    for (const auto& [x, y] : pts) {
      xmin = std::min(xmin, x), xmax = std::max(xmax, x);
      ymin = std::min(ymin, y), ymax = std::max(ymax, y);
    }
    EXPECT_GT(ymax - ymin, 10.0);
    EXPECT_NEAR((xmax - xmin) / aspect, ymax - ymin, 0.3) << "aspect " << aspect;
  }
}

TEST(Report, LongSeriesIsDecimatedKeepingExtremes) {
  rp::LinePlot p;
  rp::Series s{.label = "long", .x = {}, .y = {}, .color = {}, .dashed = false};
  for (int i = 0; i < 100000; ++i) {
    s.x.push_back(i);
    s.y.push_back(i == 54321 ? 10.0 : std::sin(i * 0.001));
  }
  p.series = {s};
  const std::string out = rp::svg(p);
  const auto pts = polyline_points(out);
  EXPECT_LE(pts.size(), 3 * rp::kMaxRunPoints / 2 + 1);
  EXPECT_LT(out.size(), 60000u);
  const double top = std::min_element(pts.begin(), pts.end(), [](auto& a, auto& b) {
                       return a.second < b.second;
                     })->second;
  EXPECT_LT(top, 40.0);  // the spike to 10 survives near the top of the plot area
}

TEST(Report, RangePlotDifferentMagnitudes) {
  rp::RangePlot r;
  r.title = "LDI entry ranges";
  r.x_label = "entry value";
  r.bars = {{"A[1][2]", -1.5e-5, 2.5e-5, 1e-6},
            {"A[0][1]", 120.0, 480.0, 300.0},
            {"B[2][0]", -0.75, -0.25, std::nullopt},
            {"A<3>", 7.0, 7.0, 7.0}};
  const std::string s = rp::svg(r);
  EXPECT_EQ(tag_balance(s), "");
  for (const char* t : {"A[1][2]", "A[0][1]", "B[2][0]", "A&lt;3&gt;", "-1.5e-5", "2.5e-5", "1e-6",
                        "120", "480", "300", "-0.75", "-0.25", "LDI entry ranges", "entry value"})
    EXPECT_NE(s.find(t), std::string::npos) << t;
  // Every bar is visible: at least 2 px wide, the tiny one as wide as the large one relative to M.
  std::size_t bars = 0;
  for (std::size_t i = s.find("height=\"10\""); i != std::string::npos;
       i = s.find("height=\"10\"", i + 1)) {
    const std::size_t b = s.rfind("width=\"", i) + 7;
    EXPECT_GE(std::stod(s.substr(b, s.find('"', b) - b)), 2.0);
    ++bars;
  }
  EXPECT_EQ(bars, 5u);  // four rows and the legend swatch
  EXPECT_EQ(s, rp::svg(r));
}

TEST(Report, HtmlDocumentSelfContainedAndEscaped) {
  rp::HtmlDocument doc("Report <1> & \"two\"");
  doc.status_banner("certified", true);
  doc.heading("K & P", 3);
  doc.paragraph("a < b");
  doc.table({"name", "value"}, {{"<script>", "1.5"}, {"O'Brien", "x & y"}});
  doc.raw_svg(rp::svg(sample_plot()));
  rp::RangePlot r;
  r.bars = {{"A[0][0]", -1, 1, 0}};
  doc.raw_svg(rp::svg(r));
  doc.preformatted("line 1\n<line 2>");
  const std::string h = doc.str();
  EXPECT_EQ(h.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(h.find("<meta charset=\"utf-8\">"), std::string::npos);
  EXPECT_EQ(h.find("http://"), std::string::npos);
  EXPECT_EQ(h.find("https://"), std::string::npos);
  EXPECT_EQ(h.find("<script"), std::string::npos);
  EXPECT_NE(h.find("<td>&lt;script&gt;</td>"), std::string::npos);
  EXPECT_NE(h.find("<td class=\"num\">1.5</td>"), std::string::npos);
  EXPECT_NE(h.find("<td>O&#39;Brien</td><td>x &amp; y</td>"), std::string::npos);
  EXPECT_NE(h.find("<title>Report &lt;1&gt; &amp; &quot;two&quot;</title>"), std::string::npos);
  EXPECT_NE(h.find("<h3>K &amp; P</h3>"), std::string::npos);
  EXPECT_NE(h.find("<pre>line 1\n&lt;line 2&gt;</pre>"), std::string::npos);
  EXPECT_NE(h.find("banner good"), std::string::npos);
  EXPECT_EQ(tag_balance(h), "");
  const std::string file = rp::standalone_svg(rp::svg(r));
  EXPECT_EQ(file.rfind("<?xml", 0), 0u);
  EXPECT_NE(file.find("<svg xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
}

class AtomicWrite : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("trailercert_report_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, ec);
    fs::remove_all(dir_, ec);
  }
  static std::string read(const fs::path& p) {
    std::string s(static_cast<std::size_t>(fs::file_size(p)), '\0');
    std::ifstream in(p, std::ios::binary);
    in.read(s.data(), static_cast<std::streamsize>(s.size()));
    return s;
  }
  std::size_t entries() const {
    return static_cast<std::size_t>(
        std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }
  fs::path dir_;
};

TEST_F(AtomicWrite, WritesAndOverwrites) {
  const fs::path p = dir_ / "report.html";
  rp::write_file_atomically(p.string(), "first");
  EXPECT_EQ(read(p), "first");
  rp::write_file_atomically(p.string(), std::string("second\0x", 8));
  EXPECT_EQ(read(p), std::string("second\0x", 8));
  rp::write_file_atomically(p.string(), "");
  EXPECT_EQ(read(p), "");
  EXPECT_EQ(entries(), 1u);  // no temporary files left over
}

TEST_F(AtomicWrite, MissingDirectoryThrowsWithPath) {
  const std::string p = (dir_ / "no_such_dir" / "report.html").string();
  try {
    rp::write_file_atomically(p, "x");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos) << e.what();
  }
  EXPECT_EQ(entries(), 0u);
}

TEST_F(AtomicWrite, FailedRenameRemovesTemporaryAndKeepsTarget) {
  // The target is a non-empty directory: creating and writing the temporary file succeed, the
  // rename fails (even for root), so this exercises the clean-up path.
  const fs::path target = dir_ / "report.html";
  fs::create_directories(target / "inside");
  EXPECT_THROW(rp::write_file_atomically(target.string(), "contents"), std::runtime_error);
  EXPECT_EQ(entries(), 1u);
  EXPECT_TRUE(fs::is_directory(target / "inside"));
}

TEST_F(AtomicWrite, UnwritableDirectoryThrowsAndLeavesNothing) {
  // Root ignores directory permissions; sysfs refuses new files even to root.
  const bool root = ::geteuid() == 0;
  if (root && !fs::is_directory("/sys")) GTEST_SKIP() << "root, and no /sys to try";
  const fs::path dir = root ? fs::path("/sys") : dir_;
  if (!root) fs::permissions(dir_, fs::perms::owner_read | fs::perms::owner_exec);
  const std::string p = (dir / "trailercert_report_test.html").string();
  try {
    rp::write_file_atomically(p, "x");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    if (!root) {
      EXPECT_NE(std::string(e.what()).find("denied"), std::string::npos) << e.what();
    }
  }
  if (!root) fs::permissions(dir_, fs::perms::owner_all);
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find("trailercert_report_test"), std::string::npos);
}
