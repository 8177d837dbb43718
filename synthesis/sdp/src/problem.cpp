// Problem validation and the SDPA sparse format (.dat-s): reader and writer.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include <unistd.h>

#include "entry_order.hpp"
#include "trailercert/sdp.hpp"

namespace trailercert::sdp {

namespace {

std::string describe_location(const std::string& source, long line) {
  return line > 0 ? source + ":" + std::to_string(line) : source;
}

std::string shortest(double v) {
  char buffer[32];
  auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, r.ptr);
}

}  // namespace

FormatError::FormatError(std::string source, long line, const std::string& reason)
    : std::runtime_error(describe_location(source, line) + ": " + reason),
      source_(std::move(source)),
      line_(line) {}

void Problem::add(int matrix, int block, int row, int col, double value) {
  if (row > col) std::swap(row, col);
  entries.push_back({matrix, block, row, col, value});
}

std::string Problem::validate() const {
  if (num_variables < 0) return "num_variables = " + std::to_string(num_variables) + " must be >= 0";
  if (c.size() != num_variables)
    return "c has " + std::to_string(c.size()) + " entries, must have num_variables = " +
           std::to_string(num_variables);
  for (int i = 0; i < num_variables; ++i)
    if (!std::isfinite(c[i])) return "c[" + std::to_string(i) + "] = " + shortest(c[i]) + " must be finite";
  if (blocks.empty()) return "blocks is empty: an SDP needs at least one block";
  for (std::size_t k = 0; k < blocks.size(); ++k)
    if (blocks[k].dim <= 0)
      return "blocks[" + std::to_string(k) + "].dim = " + std::to_string(blocks[k].dim) + " must be >= 1";
  // Keys in the library's entry order (entry_order.hpp), built after each entry's fields are
  // checked non-negative: pairs of words compare faster than 4-tuples (thousands of small
  // blocks have hundreds of thousands of entries).
  std::vector<detail::EntryKey> keys;
  keys.reserve(entries.size());
  for (std::size_t e = 0; e < entries.size(); ++e) {
    const Entry& t = entries[e];
    const auto where = [e] { return "entries[" + std::to_string(e) + "]"; };  // only for a message
    if (t.matrix < 0 || t.matrix > num_variables)
      return where() + ".matrix = " + std::to_string(t.matrix) + " must be in [0, " + std::to_string(num_variables) + "]";
    if (t.block < 0 || t.block >= static_cast<int>(blocks.size()))
      return where() + ".block = " + std::to_string(t.block) + " must be in [0, " + std::to_string(blocks.size()) + ")";
    const Block& b = blocks[static_cast<std::size_t>(t.block)];
    if (t.row < 0 || t.col < t.row || t.col >= b.dim)
      return where() + " (row " + std::to_string(t.row) + ", col " + std::to_string(t.col) +
             ") must satisfy 0 <= row <= col < " + std::to_string(b.dim);
    if (b.kind == BlockKind::lp && t.row != t.col)
      return where() + " is off the diagonal of LP block " + std::to_string(t.block);
    if (!std::isfinite(t.value)) return where() + ".value = " + shortest(t.value) + " must be finite";
    keys.push_back(detail::entry_key(t));
  }
  if (!std::is_sorted(keys.begin(), keys.end())) std::sort(keys.begin(), keys.end());
  auto dup = std::adjacent_find(keys.begin(), keys.end());
  if (dup != keys.end()) {
    const auto [bm, cr] = *dup;  // entry_key's layout: (block, matrix), (col, row)
    return "entry (matrix " + std::to_string(bm & 0xffffffffu) + ", block " + std::to_string(bm >> 32) + ", row " +
           std::to_string(cr & 0xffffffffu) + ", col " + std::to_string(cr >> 32) + ") is given twice";
  }
  return {};
}

// ------------------------------------------------------------------------------- SDPA reader

namespace {

struct Token {
  std::string_view text;
  long line;
};

// Splits `text` into lines; the header may use { } ( ) , as separators.
class SdpaLexer {
 public:
  SdpaLexer(std::string_view text, std::string source) : text_(text), source_(std::move(source)) {}

  // The next non-empty, non-comment line; false at the end.
  bool next_line(std::vector<Token>& tokens, bool punctuation_is_space) {
    while (pos_ < text_.size()) {
      std::size_t end = text_.find('\n', pos_);
      if (end == std::string_view::npos) end = text_.size();
      std::string_view line = text_.substr(pos_, end - pos_);
      pos_ = end + 1;
      ++line_;
      if (!seen_content_ && !line.empty() && (line[0] == '"' || line[0] == '*')) continue;
      tokens.clear();
      split(line, tokens, punctuation_is_space);
      if (tokens.empty()) continue;
      seen_content_ = true;
      return true;
    }
    return false;
  }
  long line() const { return line_; }
  std::size_t offset() const { return std::min(pos_, text_.size()); }  // where the next line starts
  const std::string& source() const { return source_; }
  [[noreturn]] void fail(long line, const std::string& reason) const { throw FormatError(source_, line, reason); }

 private:
  void split(std::string_view line, std::vector<Token>& out, bool punct) const {
    std::size_t i = 0;
    auto is_sep = [&](char ch) {
      return ch == ' ' || ch == '\t' || ch == '\r' || ch == '\f' || ch == '\v' ||
             (punct && (ch == ',' || ch == '{' || ch == '}' || ch == '(' || ch == ')'));
    };
    while (i < line.size()) {
      while (i < line.size() && is_sep(line[i])) ++i;
      std::size_t j = i;
      while (j < line.size() && !is_sep(line[j])) ++j;
      if (j > i) out.push_back({line.substr(i, j - i), line_});
      i = j;
    }
  }

  std::string_view text_;
  std::string source_;
  std::size_t pos_ = 0;
  long line_ = 0;
  bool seen_content_ = false;
};

long parse_integer(const SdpaLexer& lex, const Token& t, const char* what) {
  std::string_view text = t.text;
  if (!text.empty() && text[0] == '+') text.remove_prefix(1);
  long v = 0;
  auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || p != text.data() + text.size()) {
    // SDPA writers sometimes print integers as "3.0": accept an integral real.
    double d = 0;
    auto [q, ec2] = std::from_chars(text.data(), text.data() + text.size(), d);
    if (ec2 != std::errc() || q != text.data() + text.size() || d != std::floor(d) || std::fabs(d) > 1e9)
      lex.fail(t.line, std::string(what) + " '" + std::string(t.text) + "' is not an integer");
    v = static_cast<long>(d);
  }
  return v;
}

double parse_real(const SdpaLexer& lex, const Token& t, const char* what) {
  // A NUL-terminated copy in which Fortran exponents (D) become e: on the stack for the usual
  // lengths (a std::string of a 22-character number was an allocation per entry).
  char local[64];
  std::string long_copy;
  const std::size_t size = t.text.size();
  char* text = local;
  if (size >= sizeof local) {
    long_copy.assign(t.text);
    text = long_copy.data();
  } else {
    std::copy(t.text.begin(), t.text.end(), local);
    local[size] = '\0';
  }
  for (std::size_t i = 0; i < size; ++i)
    if (text[i] == 'D' || text[i] == 'd') text[i] = 'e';
  auto fail = [&](const char* reason) { lex.fail(t.line, std::string(what) + " '" + std::string(text, size) + "' " + reason); };
  const char* b = text;
  if (size > 0 && text[0] == '+') ++b;
  double v = 0;
  auto [p, ec] = std::from_chars(b, text + size, v);
  if (ec == std::errc::result_out_of_range && p == text + size) {
    // Out of range is an overflow (rejected) or an underflow to (sub)normal zero (accepted);
    // either way the whole token must be the number ("1e-400xyz" is not one).
    const double approx = std::strtod(b, nullptr);
    if (std::isfinite(approx) && std::fabs(approx) < 1.0) return approx;
    fail("is not a finite double");
  }
  if (ec == std::errc() && !std::isfinite(v)) fail("is not a finite double");
  if (ec != std::errc() || p != text + size) fail("is not a number");
  if (!std::isfinite(v)) fail("is not finite");
  return v;
}

// The whole file in one string (through a stringstream it was copied twice more; 1.5 MiB for
// tdt-backward-box-1024, and each copy's pages are first touched).
std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FormatError(path, 0, "cannot open the file");
  std::string text;
  std::error_code size_unknown;
  const auto size = std::filesystem::file_size(path, size_unknown);
  if (!size_unknown) text.reserve(static_cast<std::size_t>(size));
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) text.append(chunk, static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw FormatError(path, 0, "cannot read the file");
  return text;
}

// The header, as far as the block sizes: m, the number of blocks and their sizes (read).
// next_number_token then continues with the objective vector.  The numbers may span lines, so
// the tokens of the line in progress are held in `pending` from `pending_pos` on.
struct HeaderReader {
  explicit HeaderReader(SdpaLexer& lexer) : lex(lexer) {}
  SdpaLexer& lex;
  std::vector<Token> pending;
  std::size_t pending_pos = 0;

  Token next_number_token(const char* missing) {
    while (pending_pos >= pending.size()) {
      pending_pos = 0;
      if (!lex.next_line(pending, true)) lex.fail(lex.line(), std::string("truncated: ") + missing);
    }
    return pending[pending_pos++];
  }
  // The line of the last number must end with it (`why`: what a further number would be).
  void end_of_line(const std::string& why) const {
    if (pending_pos < pending.size()) lex.fail(pending[pending_pos].line, why);
  }

  Shape read() {
    Shape shape;
    std::vector<Token> line;
    // m and the number of blocks: the first number on each of their lines (SDPA allows a
    // trailing comment such as "= mDIM").
    if (!lex.next_line(line, true)) lex.fail(lex.line(), "truncated: the number of variables m is missing");
    auto before_comment = [](Token t) {  // "2=mDIM": the count ends where the comment begins
      const auto eq = t.text.find('=');
      if (eq != std::string_view::npos && eq > 0) t.text = t.text.substr(0, eq);
      return t;
    };
    const long m = parse_integer(lex, before_comment(line[0]), "the number of variables m");
    if (m < 0 || m > 100000000) lex.fail(line[0].line, "m = " + std::to_string(m) + " must be in [0, 1e8]");
    if (!lex.next_line(line, true)) lex.fail(lex.line(), "truncated: the number of blocks is missing");
    const long nblocks = parse_integer(lex, before_comment(line[0]), "the number of blocks");
    if (nblocks < 1 || nblocks > 100000000)
      lex.fail(line[0].line, "the number of blocks " + std::to_string(nblocks) + " must be in [1, 1e8]");
    shape.num_variables = static_cast<int>(m);
    for (long k = 0; k < nblocks; ++k) {
      Token t = next_number_token("the block sizes end early");
      long size = parse_integer(lex, t, "the block size");
      if (size == 0 || std::labs(size) > 1000000)
        lex.fail(t.line, "block " + std::to_string(k + 1) + " has size " + std::to_string(size) +
                             "; it must be nonzero (negative: an LP block) with |size| <= 1e6");
      shape.blocks.push_back({size > 0 ? BlockKind::psd : BlockKind::lp, static_cast<int>(std::labs(size))});
    }
    end_of_line("more block sizes than the " + std::to_string(nblocks) + " declared");
    return shape;
  }
};

}  // namespace

Problem parse_sdpa(const std::string& text, const std::string& source_name) {
  SdpaLexer lex(text, source_name);
  HeaderReader header(lex);
  Shape shape = header.read();
  Problem problem;
  problem.num_variables = shape.num_variables;
  problem.blocks = std::move(shape.blocks);
  const long m = problem.num_variables;
  const long nblocks = static_cast<long>(problem.blocks.size());
  std::vector<Token> line;
  // Read before allocating: a three-line file must not make the reader allocate for m = 1e8.
  std::vector<double> c;
  c.reserve(static_cast<std::size_t>(std::min<long>(m, 1 << 20)));
  for (long i = 0; i < m; ++i) c.push_back(parse_real(lex, header.next_number_token("the objective vector c ends early"), "c entry"));
  problem.c = Eigen::Map<const Eigen::VectorXd>(c.data(), static_cast<Eigen::Index>(c.size()));
  header.end_of_line("the objective vector c has more than m = " + std::to_string(m) + " entries");

  // Entries: "matrix block row col value", one per line: at most one per line left, and one
  // per 10 characters (the shortest entry line, "1 1 1 1 1\n"), whichever is fewer.
  const auto rest = text.begin() + static_cast<std::ptrdiff_t>(lex.offset());
  const auto most_entries = std::min(static_cast<std::size_t>(std::count(rest, text.end(), '\n')) + 1,
                                     static_cast<std::size_t>(text.end() - rest) / 10 + 1);
  problem.entries.reserve(most_entries);
  // An entry given twice (also as its mirror) cannot occur while the entries come in strictly
  // increasing order, by matrix and then block or by block and then matrix (the orders writers
  // use), so the set of positions seen is built only from the first entry out of both orders
  // on, from the lines kept till then.  (Its nodes, 55 000 of them for
  // tdt-backward-box-1024, were 3.5 MiB of first-touched memory.)
  // The two orders, and a position's key in the set (each entry's row ≤ col, 0-based).
  auto matrix_major = [](const Entry& e) { return std::tie(e.matrix, e.block, e.row, e.col); };
  auto block_major = [](const Entry& e) { return std::tie(e.block, e.matrix, e.row, e.col); };
  using Position = std::tuple<int, int, int, int>;
  std::map<Position, long> seen;
  bool by_matrix = true, by_block = true;  // the entries so far in strictly increasing order
  std::vector<long> entry_lines;           // their lines, while they are; dropped once the set is built
  entry_lines.reserve(most_entries);
  while (lex.next_line(line, false)) {
    const long ln = line[0].line;
    if (line.size() != 5)
      lex.fail(ln, "an entry needs 5 fields (matrix block row col value), this line has " + std::to_string(line.size()));
    const long mat = parse_integer(lex, line[0], "the matrix number");
    const long blk = parse_integer(lex, line[1], "the block number");
    long row = parse_integer(lex, line[2], "the row index");
    long col = parse_integer(lex, line[3], "the column index");
    const double value = parse_real(lex, line[4], "the value");
    if (mat < 0 || mat > m)
      lex.fail(ln, "matrix number " + std::to_string(mat) + " is out of range [0, " + std::to_string(m) + "]");
    if (blk < 1 || blk > nblocks)
      lex.fail(ln, "block number " + std::to_string(blk) + " is out of range [1, " + std::to_string(nblocks) + "]");
    const Block& b = problem.blocks[static_cast<std::size_t>(blk - 1)];
    if (row < 1 || row > b.dim || col < 1 || col > b.dim)
      lex.fail(ln, "index (" + std::to_string(row) + ", " + std::to_string(col) + ") is out of range for block " +
                       std::to_string(blk) + " of size " + std::to_string(b.dim));
    if (b.kind == BlockKind::lp && row != col)
      lex.fail(ln, "index (" + std::to_string(row) + ", " + std::to_string(col) + ") is off the diagonal of LP block " +
                       std::to_string(blk));
    if (row > col) std::swap(row, col);
    const Entry entry{int(mat), int(blk - 1), int(row - 1), int(col - 1), value};
    if ((by_matrix || by_block) && !problem.entries.empty()) {
      const Entry& previous = problem.entries.back();
      by_matrix = by_matrix && matrix_major(previous) < matrix_major(entry);
      by_block = by_block && block_major(previous) < block_major(entry);
      if (!by_matrix && !by_block) {  // from here on by the set: the entries so far go in first
        for (std::size_t k = 0; k < problem.entries.size(); ++k) seen.emplace(matrix_major(problem.entries[k]), entry_lines[k]);
        std::vector<long>().swap(entry_lines);
      }
    }
    if (by_matrix || by_block) {
      entry_lines.push_back(ln);
    } else if (auto [it, inserted] = seen.emplace(matrix_major(entry), ln); !inserted) {
      lex.fail(ln, "entry (matrix " + std::to_string(mat) + ", block " + std::to_string(blk) + ", " +
                       std::to_string(row) + ", " + std::to_string(col) + ") was already given on line " +
                       std::to_string(it->second) + " (possibly as its mirror)");
    }
    problem.entries.push_back(entry);
  }
  return problem;
}

Shape read_sdpa_shape(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FormatError(path, 0, "cannot open the file");
  // The first 64 KiB up to their last line break (a number is never cut) hold the header of
  // any file but one with thousands of blocks; otherwise, or when that part is not a header,
  // the whole file decides, with read_sdpa's messages.
  std::string text(std::size_t{1} << 16, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw FormatError(path, 0, "cannot read the file");
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (!in.eof()) {
    const auto last_break = text.rfind('\n');
    text.resize(last_break == std::string::npos ? 0 : last_break + 1);
    try {
      SdpaLexer lex(text, path);
      return HeaderReader(lex).read();
    } catch (const FormatError&) {
      // Read on: the header is longer, or its error is reported from the whole file.
    }
    text = read_file(path);
  }
  SdpaLexer lex(text, path);
  return HeaderReader(lex).read();
}

Problem read_sdpa(const std::string& path) { return parse_sdpa(read_file(path), path); }

std::string format_sdpa(const Problem& problem) {
  if (std::string why = problem.validate(); !why.empty()) throw std::invalid_argument("format_sdpa: " + why);
  std::string out;
  out += "\"written by trailercert\"\n";
  out += std::to_string(problem.num_variables) + "\n" + std::to_string(problem.blocks.size()) + "\n";
  for (std::size_t k = 0; k < problem.blocks.size(); ++k) {
    const Block& b = problem.blocks[k];
    out += (k ? " " : "") + std::to_string(b.kind == BlockKind::lp ? -b.dim : b.dim);
  }
  out += "\n";
  for (int i = 0; i < problem.num_variables; ++i) out += (i ? " " : "") + shortest(problem.c[i]);
  out += "\n";
  std::vector<Entry> sorted = problem.entries;
  std::sort(sorted.begin(), sorted.end(), [](const Entry& a, const Entry& b) {
    return std::tie(a.matrix, a.block, a.row, a.col) < std::tie(b.matrix, b.block, b.row, b.col);
  });
  for (const Entry& e : sorted)
    out += std::to_string(e.matrix) + " " + std::to_string(e.block + 1) + " " + std::to_string(e.row + 1) + " " +
           std::to_string(e.col + 1) + " " + shortest(e.value) + "\n";
  return out;
}

void write_sdpa(const Problem& problem, const std::string& path) {
  const std::string text = format_sdpa(problem);
  const std::filesystem::path target(path);
  std::filesystem::path temp = target;
  temp += ".tmp." + std::to_string(::getpid());  // unique per process; renamed into place
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (out) {
      out << text;
      out.flush();
    }
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(temp, ignored);
      throw std::runtime_error("cannot write " + temp.string());
    }
  }
  std::filesystem::rename(temp, target);
}

}  // namespace trailercert::sdp
