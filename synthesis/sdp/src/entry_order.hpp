// The one order of a Problem's entries the library works in: by block, matrix (F₀ first), col,
// row — the order lmi::Program::compile writes.  Problem::validate sorts by it to find
// duplicates and the solver's setup to group each block's terms, so a problem already in this
// order is sorted by neither.
#pragma once

#include <cstdint>
#include <utility>

#include "trailercert/sdp.hpp"

namespace trailercert::sdp::detail {

// The key as two packed words, (block, matrix) and (col, row), high field in the high half:
// integer comparisons in place of 4-tuples.  Exact for the non-negative fields of a validated
// entry (and of any entry whose fields validate() has checked before it builds the key).
using EntryKey = std::pair<std::uint64_t, std::uint64_t>;

inline EntryKey entry_key(const Entry& e) {
  const auto pack = [](int high, int low) {
    return static_cast<std::uint64_t>(static_cast<std::uint32_t>(high)) << 32 | static_cast<std::uint32_t>(low);
  };
  return {pack(e.block, e.matrix), pack(e.col, e.row)};
}

}  // namespace trailercert::sdp::detail
