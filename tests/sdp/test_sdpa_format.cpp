// The SDPA sparse format: round trip, and every malformed-file rule with its line number.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "sdp_test_support.hpp"
#include "trailercert/sdp.hpp"

namespace trailercert::sdp {
namespace {

const char* kSmall =
    "\"a comment line\"\n"
    "* another comment\n"
    "2 = mDIM\n"
    "2 = nBLOCK\n"
    "{2, -3}\n"
    "1.0 -2.5\n"
    "0 1 1 1 1.0\n"
    "0 2 3 3 -0.5\n"
    "1 1 1 2 0.1\n"
    "2 1 2 2 3.0\n"
    "2 2 1 1 1e-3\n";

TEST(SdpaFormat, ParsesHeaderPunctuationAndEntries) {
  Problem p = parse_sdpa(kSmall, "small");
  EXPECT_EQ(p.num_variables, 2);
  ASSERT_EQ(p.blocks.size(), 2u);
  EXPECT_EQ(p.blocks[0].kind, BlockKind::psd);
  EXPECT_EQ(p.blocks[0].dim, 2);
  EXPECT_EQ(p.blocks[1].kind, BlockKind::lp);
  EXPECT_EQ(p.blocks[1].dim, 3);
  EXPECT_EQ(p.c[0], 1.0);
  EXPECT_EQ(p.c[1], -2.5);
  ASSERT_EQ(p.entries.size(), 5u);
  EXPECT_EQ(p.entries[2].matrix, 1);
  EXPECT_EQ(p.entries[2].row, 0);
  EXPECT_EQ(p.entries[2].col, 1);
  EXPECT_EQ(p.entries[2].value, 0.1);
  EXPECT_TRUE(p.validate().empty());
}

TEST(SdpaFormat, LowerTriangleEntriesAreMirrored) {
  Problem p = parse_sdpa("1\n1\n2\n1\n1 1 2 1 4.0\n");
  ASSERT_EQ(p.entries.size(), 1u);
  EXPECT_EQ(p.entries[0].row, 0);
  EXPECT_EQ(p.entries[0].col, 1);
}

TEST(SdpaFormat, WriterRoundTripsEveryDoubleExactly) {
  Problem p;
  p.num_variables = 2;
  p.blocks = {{BlockKind::psd, 3}, {BlockKind::lp, 2}};
  p.c = Eigen::Vector2d(1.0 / 3.0, -std::nextafter(1.0, 2.0));
  p.add(0, 0, 2, 0, 0.1);
  p.add(1, 0, 1, 1, 5e-324);
  p.add(2, 1, 1, 1, -1.7976931348623157e308);
  p.add(2, 0, 0, 2, std::acos(-1.0));
  Problem q = parse_sdpa(format_sdpa(p));
  ASSERT_EQ(q.entries.size(), p.entries.size());
  EXPECT_EQ(q.c[0], p.c[0]);
  EXPECT_EQ(q.c[1], p.c[1]);
  auto key = [](const Entry& e) { return std::make_tuple(e.matrix, e.block, e.row, e.col); };
  for (const Entry& e : p.entries) {
    bool found = false;
    for (const Entry& f : q.entries)
      if (key(e) == key(f)) {
        EXPECT_EQ(e.value, f.value);
        found = true;
      }
    EXPECT_TRUE(found);
  }
}

TEST(SdpaFormat, WriteIsAtomicAndReadBack) {
  const auto dir = std::filesystem::temp_directory_path() / "trailercert-sdpa-test";
  std::filesystem::create_directories(dir);
  const auto path = (dir / "p.dat-s").string();
  Problem p = parse_sdpa(kSmall);
  write_sdpa(p, path);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  Problem q = read_sdpa(path);
  EXPECT_EQ(format_sdpa(p), format_sdpa(q));
  std::filesystem::remove_all(dir);
}

struct Malformed {
  const char* name;
  const char* text;
  long line;
  const char* reason;  // a fragment of the message
};

void PrintTo(const Malformed& m, std::ostream* os) { *os << m.name; }

class SdpaMalformed : public ::testing::TestWithParam<Malformed> {};

TEST_P(SdpaMalformed, ReportsLineAndReason) {
  const Malformed& m = GetParam();
  try {
    parse_sdpa(m.text, "bad.dat-s");
    FAIL() << m.name << ": accepted";
  } catch (const FormatError& e) {
    EXPECT_EQ(e.line(), m.line) << m.name << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find(m.reason), std::string::npos) << m.name << ": " << e.what();
    const std::string where = m.line > 0 ? "bad.dat-s:" + std::to_string(m.line) + ":" : "bad.dat-s:";
    EXPECT_EQ(std::string(e.what()).rfind(where, 0), 0u) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Rules, SdpaMalformed,
    ::testing::Values(
        Malformed{"empty", "", 0, "truncated"},
        Malformed{"m not a number", "two\n1\n2\n1\n", 1, "not an integer"},
        Malformed{"negative m", "-1\n1\n2\n", 1, "must be in"},
        Malformed{"no blocks", "1\n0\n2\n1\n", 2, "number of blocks"},
        Malformed{"block size zero", "1\n2\n2 0\n1\n", 3, "nonzero"},
        Malformed{"too many block sizes", "1\n1\n2 3\n1\n", 3, "more block sizes"},
        Malformed{"c too short", "2\n1\n2\n1.0\n", 4, "ends early"},
        Malformed{"c too long", "1\n1\n2\n1.0 2.0\n", 4, "more than m"},
        Malformed{"c not a number", "1\n1\n2\nabc\n", 4, "not a number"},
        Malformed{"c infinite", "1\n1\n2\ninf\n", 4, "finite"},
        Malformed{"c NaN", "1\n1\n2\nnan\n", 4, "finite"},
        Malformed{"c overflow", "1\n1\n2\n1e999\n", 4, "finite"},
        Malformed{"c underflow with trailing junk", "1\n1\n2\n1e-400xyz\n", 4, "not a number"},
        Malformed{"truncated entry", "1\n1\n2\n1\n1 1 1 1\n", 5, "5 fields"},
        Malformed{"matrix out of range", "1\n1\n2\n1\n2 1 1 1 1.0\n", 5, "matrix number 2"},
        Malformed{"block out of range", "1\n1\n2\n1\n1 2 1 1 1.0\n", 5, "block number 2"},
        Malformed{"row out of range", "1\n1\n2\n1\n1 1 3 1 1.0\n", 5, "out of range"},
        Malformed{"index zero", "1\n1\n2\n1\n1 1 0 1 1.0\n", 5, "out of range"},
        Malformed{"value not a number", "1\n1\n2\n1\n1 1 1 1 x\n", 5, "not a number"},
        Malformed{"value NaN", "1\n1\n2\n1\n1 1 1 1 NaN\n", 5, "finite"},
        Malformed{"fractional index", "1\n1\n2\n1\n1 1 1.5 1 1\n", 5, "not an integer"},
        Malformed{"off-diagonal LP entry", "1\n1\n-2\n1\n1 1 1 2 1.0\n", 5, "off the diagonal"},
        Malformed{"entry twice", "1\n1\n2\n1\n1 1 1 2 1.0\n1 1 1 2 2.0\n", 6, "already given on line 5"},
        Malformed{"asymmetric entry twice", "1\n1\n2\n1\n1 1 1 2 1.0\n1 1 2 1 1.5\n", 6, "mirror"},
        // Repeats after the entries have left both increasing orders (by matrix, by block),
        // and a repeat on an earlier line than another error.
        Malformed{"entry twice, out of order", "2\n2\n2 2\n1 1\n2 1 1 1 1.0\n1 2 1 2 1.0\n1 1 2 2 1.0\n2 1 1 1 3.0\n",
                  8, "already given on line 5"},
        Malformed{"mirror twice, out of order", "2\n2\n2 2\n1 1\n1 2 1 2 1.0\n2 1 1 1 1.0\n1 1 1 1 1.0\n1 2 2 1 3.0\n",
                  8, "already given on line 5"},
        Malformed{"entry twice, block-major", "2\n2\n2 2\n1 1\n1 1 1 1 1.0\n2 1 1 2 1.0\n1 2 1 1 1.0\n2 2 2 2 1.0\n2 1 2 1 3.0\n",
                  9, "already given on line 6"},
        Malformed{"repeat before a bad line", "1\n1\n2\n1\n1 1 1 2 1.0\n1 1 1 1 1.0\n1 1 2 1 3.0\n1 1 9 9 1.0\n", 7,
                  "already given on line 5"}),
    testing::NameOf{});

TEST(SdpaFormat, AcceptsSignedCountsGluedCommentsAndUnderflow) {
  Problem p = parse_sdpa("+1=mDIM\n1=nBLOCK\n+2\n1e-400\n1 1 1 1 +2.5\n0 1 2 2 1e-320\n");
  EXPECT_EQ(p.num_variables, 1);
  EXPECT_EQ(p.c[0], 0.0);  // underflows to zero: a legal, tiny value, not an error
  EXPECT_EQ(p.entries[0].value, 2.5);
  EXPECT_GT(p.entries[1].value, 0.0);  // subnormal
}

TEST(SdpaFormat, HugeDeclaredCountsAreRejectedWithoutAllocating) {
  try {
    parse_sdpa("100000000\n1\n2\n1 2 3\n");
    FAIL() << "accepted";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("ends early"), std::string::npos) << e.what();
  }
}

TEST(SdpaFormat, MissingFileIsAFormatError) {
  EXPECT_THROW(read_sdpa("/nonexistent/trailercert.dat-s"), FormatError);
  EXPECT_THROW(read_sdpa_shape("/nonexistent/trailercert.dat-s"), FormatError);
}

// read_sdpa_shape reads the header alone: the same m and blocks as read_sdpa, also for a header
// longer than the first part it reads, and the same error for a bad header; what follows the
// block sizes is not read.
TEST(SdpaFormat, ShapeFromTheHeaderAlone) {
  const auto dir = std::filesystem::temp_directory_path() / ("trailercert-sdpa-shape-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    const auto path = (dir / name).string();
    std::ofstream(path) << text;
    return path;
  };
  auto expect_same = [](const std::string& path) {
    const Shape shape = read_sdpa_shape(path);
    const Problem problem = read_sdpa(path);
    EXPECT_EQ(shape.num_variables, problem.num_variables);
    ASSERT_EQ(shape.blocks.size(), problem.blocks.size());
    for (std::size_t k = 0; k < shape.blocks.size(); ++k) {
      EXPECT_EQ(shape.blocks[k].kind, problem.blocks[k].kind);
      EXPECT_EQ(shape.blocks[k].dim, problem.blocks[k].dim);
    }
  };
  expect_same(write("small.dat-s", kSmall));
  const Shape small = read_sdpa_shape((dir / "small.dat-s").string());
  EXPECT_EQ(small.num_variables, 2);
  ASSERT_EQ(small.blocks.size(), 2u);
  EXPECT_EQ(small.blocks[1].kind, BlockKind::lp);
  EXPECT_EQ(small.blocks[1].dim, 3);
  // 40 000 blocks, 10 sizes a line: about 85 KiB of header.
  std::string many = "1\n40000\n";
  for (int k = 0; k < 40000; ++k) many += (k % 7 == 0 ? "-2" : "3") + std::string(k % 10 == 9 ? "\n" : " ");
  many += "1.0\n1 1 1 1 1.0\n";
  expect_same(write("many.dat-s", many));
  // A bad block size after the first 64 KiB: reported from the whole file, as read_sdpa does.
  std::string late = many;
  late.replace(late.find("3 3 3", 70000), 1, "0");  // past the first 64 KiB
  const auto late_path = write("late.dat-s", late);
  try {
    read_sdpa_shape(late_path);
    FAIL() << "accepted";
  } catch (const FormatError& e) {
    try {
      read_sdpa(late_path);
      FAIL() << "accepted";
    } catch (const FormatError& full) {
      EXPECT_EQ(e.line(), full.line());
      EXPECT_STREQ(e.what(), full.what());
    }
  }
  // The entries are not read: a bad one does not matter to the shape, in a small file or past
  // the first 64 KiB of a large one (whose header is read from that part alone).
  const auto bad_entry = write("bad-entry.dat-s", std::string(kSmall) + "x y z\n");
  EXPECT_EQ(read_sdpa_shape(bad_entry).num_variables, 2);
  EXPECT_THROW(read_sdpa(bad_entry), FormatError);
  std::string large = kSmall;
  while (large.size() < 100000) large += "1 2 2 2 0.5\n";  // repeats: an error for read_sdpa
  const auto large_path = write("large.dat-s", large + "x y z\n");
  EXPECT_EQ(read_sdpa_shape(large_path).blocks.size(), 2u);
  EXPECT_THROW(read_sdpa(large_path), FormatError);
  // CRLF line ends, comment lines, punctuation and no final line break.
  const auto crlf = write("crlf.dat-s", "\"comment\"\r\n* more\r\n1\r\n2\r\n{3, (-2)}\r\n1.0\r\n1 1 1 1 1.0");
  expect_same(crlf);
  EXPECT_EQ(read_sdpa_shape(crlf).blocks[0].dim, 3);
  std::filesystem::remove_all(dir);
}

TEST(SdpaFormat, ValidateNamesTheRule) {
  Problem p;
  p.num_variables = 1;
  p.blocks = {{BlockKind::psd, 2}};
  p.c = Eigen::VectorXd::Ones(1);
  p.entries.push_back({1, 0, 1, 0, 1.0});  // lower triangle given directly
  EXPECT_NE(p.validate().find("row <= col"), std::string::npos);
  p.entries = {{1, 0, 0, 1, 1.0}, {1, 0, 0, 1, 2.0}};
  EXPECT_NE(p.validate().find("given twice"), std::string::npos);
  // Out of order (the duplicate check sorts), in a second block and off the diagonal: the
  // message decodes every field of the packed sort key.
  p.num_variables = 3;
  p.c = Eigen::VectorXd::Ones(3);
  p.blocks = {{BlockKind::psd, 2}, {BlockKind::psd, 5}};
  p.entries = {{3, 1, 2, 4, 1.0}, {0, 0, 0, 0, 1.0}, {1, 1, 0, 0, 1.0}, {3, 1, 2, 4, -1.0}};
  EXPECT_NE(p.validate().find("entry (matrix 3, block 1, row 2, col 4) is given twice"), std::string::npos)
      << p.validate();
  p.entries.pop_back();
  EXPECT_EQ(p.validate(), "");
  p.num_variables = 1;
  p.c = Eigen::VectorXd::Ones(1);
  p.blocks = {{BlockKind::psd, 2}};
  p.entries = {{2, 0, 0, 0, 1.0}};
  EXPECT_NE(p.validate().find(".matrix = 2"), std::string::npos);
  p.entries.clear();
  p.c = Eigen::VectorXd::Ones(2);
  EXPECT_NE(p.validate().find("c has 2 entries"), std::string::npos);
  p.c = Eigen::VectorXd::Ones(1);
  p.blocks.clear();
  EXPECT_NE(p.validate().find("at least one block"), std::string::npos);
}

}  // namespace
}  // namespace trailercert::sdp
