// Any byte string given to the checker ends in a verdict: never a crash, a hang, a leak or
// undefined behaviour (under ASan + UBSan), and malformed input is always reported as such.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "trailercert/check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using trailercert::check::Verdict;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const trailercert::check::Result r = trailercert::check::check_certificate(text, "<fuzz>");
  const bool consistent = (r.verdict == Verdict::valid && r.claim.empty()) ||
                          (r.verdict == Verdict::invalid && !r.claim.empty() && r.claim != "format") ||
                          (r.verdict == Verdict::malformed && r.claim == "format" && !r.detail.empty());
  if (!consistent || r.Summary().empty()) __builtin_trap();
  return 0;
}
