// The command-line tools' malloc policy (tools/trailercert/allocator_policy.hpp): the heap's
// next few MiB marked for transparent huge pages, where the kernel offers them on request.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../../tools/trailercert/allocator_policy.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define TRAILERCERT_OWN_MALLOC 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TRAILERCERT_OWN_MALLOC 1
#endif
#endif

namespace {

// The mapping of /proc/self/smaps that holds `address`: its first line (range, permissions,
// name) and its VmFlags; both empty when no mapping holds it.
struct Mapping {
  std::string header, flags;
};
Mapping mapping_at(const void* address) {
  const auto a = reinterpret_cast<std::uintptr_t>(address);
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  Mapping current;
  bool inside = false;
  while (std::getline(smaps, line)) {
    std::uintptr_t lo = 0, hi = 0;
    char dash = 0;
    std::istringstream range(line);
    if (range >> std::hex >> lo >> dash >> hi && dash == '-') {
      inside = lo <= a && a < hi;
      current.header = line;
      continue;
    }
    if (inside && line.rfind("VmFlags:", 0) == 0) return {current.header, line.substr(8)};
  }
  return {};
}

// THP on request: "[always]" or "[madvise]" in the kernel's setting.
bool kernel_offers_huge_pages() {
  std::ifstream setting("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string s;
  std::getline(setting, s);
  return s.find("[always]") != std::string::npos || s.find("[madvise]") != std::string::npos;
}

TEST(AllocatorPolicy, MarksTheHeapsNextMebibytesForHugePages) {
#if !defined(__GLIBC__) || !defined(__linux__)
  GTEST_SKIP() << "glibc on Linux only";
#endif
#ifdef TRAILERCERT_OWN_MALLOC
  GTEST_SKIP() << "AddressSanitizer's allocator is not glibc's heap";
#endif
  if (!kernel_offers_huge_pages()) GTEST_SKIP() << "this kernel has transparent huge pages off";
  if (trailercert::cli::detail::user_tunes_malloc()) GTEST_SKIP() << "the policy leaves a user's own malloc settings alone";
  trailercert::cli::keep_freed_memory();
  trailercert::cli::back_heap_with_huge_pages(std::size_t{8} << 20);
  // What is allocated next comes from the marked top of the heap: its middle is in a mapping
  // madvised MADV_HUGEPAGE ("hg").
  std::vector<char> next(std::size_t{6} << 20, 1);
  const Mapping m = mapping_at(next.data() + next.size() / 2);
  ASSERT_FALSE(m.header.empty()) << "no mapping found in /proc/self/smaps";
  // Another allocator in the process (valgrind's, an LD_PRELOADed one, a sanitizer's) does not
  // take the block from glibc's heap: nothing to test then.
  if (m.header.find("[heap]") == std::string::npos) GTEST_SKIP() << "not glibc's heap: " << m.header;
  EXPECT_NE(m.flags.find(" hg"), std::string::npos) << m.header << "\nVmFlags:" << m.flags;
}

}  // namespace
