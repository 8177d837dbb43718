// The Fortran runtime routine of the static front end (tools/trailercert-sdp/fortran_runtime.cpp):
// Fortran's concatenation into a fixed-length string, as LAPACK's callers of ILAENV use it.
#include <gtest/gtest.h>

#include <cstddef>
#include <string>

extern "C" void _gfortran_concat_string(std::size_t dest_length, char* dest, std::size_t first_length, const char* first,
                                        std::size_t second_length, const char* second);

namespace {
// dest of `length` characters (guarded by '#' on both sides) = first // second.
std::string concat(std::size_t length, const std::string& first, const std::string& second) {
  std::string buffer(length + 2, '#');
  _gfortran_concat_string(length, buffer.data() + 1, first.size(), first.data(), second.size(), second.data());
  EXPECT_EQ(buffer.front(), '#');
  EXPECT_EQ(buffer.back(), '#') << "written past the destination";
  return buffer.substr(1, length);
}
}  // namespace

TEST(FortranRuntime, ConcatenatesPadsAndTruncatesLikeAFortranAssignment) {
  EXPECT_EQ(concat(2, "L", "N"), "LN");        // DORMTR's SIDE // TRANS, exactly the length
  EXPECT_EQ(concat(5, "L", "N"), "LN   ");     // blank-padded
  EXPECT_EQ(concat(3, "ab", "cd"), "abc");     // the second cut off
  EXPECT_EQ(concat(1, "ab", "cd"), "a");       // the first cut off, the second not read
  EXPECT_EQ(concat(2, "ab", "cd"), "ab");
  EXPECT_EQ(concat(4, "", "xy"), "xy  ");      // an empty first
  EXPECT_EQ(concat(3, "xy", ""), "xy ");       // an empty second
  EXPECT_EQ(concat(0, "ab", "cd"), "");        // nothing to write
}
