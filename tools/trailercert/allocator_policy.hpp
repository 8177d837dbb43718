// How the command-line tools ask glibc's malloc to keep freed memory: a process-wide policy, so it
// is set by each main(), never by a library.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>  // defines __GLIBC__ on glibc; std::getenv, std::malloc

#if defined(__GLIBC__)
#include <malloc.h>
#endif
#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace trailercert::cli {

namespace detail {
// A user's own choice of where glibc's malloc keeps memory, which keep_freed_memory leaves alone.
inline bool user_sets_malloc_thresholds() {
  for (const char* name : {"GLIBC_TUNABLES", "MALLOC_MMAP_THRESHOLD_", "MALLOC_TRIM_THRESHOLD_", "MALLOC_TOP_PAD_",
                           "MALLOC_MMAP_MAX_"})
    if (std::getenv(name)) return true;
  return false;
}
// ... and what else makes back_heap_with_huge_pages stand aside: MALLOC_PERTURB_ fills every
// block on malloc and free (the reservation would touch all of it), MALLOC_CHECK_ changes the
// allocator's bookkeeping.  (MALLOC_ARENA_MAX and the like, common in containers, concern
// other threads' arenas, not the main heap: left out.)
inline bool user_tunes_malloc() {
  return user_sets_malloc_thresholds() || std::getenv("MALLOC_PERTURB_") || std::getenv("MALLOC_CHECK_");
}
// Whether keep_freed_memory's policy is in force (both of its mallopt calls succeeded).
inline bool& freed_memory_kept() {
  static bool kept = false;
  return kept;
}
}  // namespace detail

// Keeps blocks of up to 32 MiB on the heap and does not return the heap's top to the system
// until 64 MiB of it are free.  The SDP solver allocates and frees its n×n temporaries (LAPACK
// workspaces, products) every iteration; with glibc's defaults those above 128 KiB are mapped
// and unmapped each time and so faulted in again page by page: on SDPLIB's gpp100 this took
// 3206 page faults and 164 ms a solve against 954 and 139 ms with this policy (docs/sdp.md).
// The cost: memory freed stays with the process, up to 64 MiB at the heap's top plus what is
// free below it; peak RSS rose 1–5 % on the SDPLIB files (gpp100 10.9 → 11.5 MiB).  A user's
// own setting (GLIBC_TUNABLES, MALLOC_MMAP_THRESHOLD_ and the like) is left alone.
inline void keep_freed_memory() {
#if defined(__GLIBC__) && defined(M_MMAP_THRESHOLD) && defined(M_TRIM_THRESHOLD)
  if (detail::user_sets_malloc_thresholds()) return;
  // 32 MiB: the largest threshold mallopt(3) documents for 64-bit systems (a failed call, as
  // on a 32-bit one, leaves glibc's default: only speed depends on it).
  detail::freed_memory_kept() = mallopt(M_MMAP_THRESHOLD, 32 << 20) == 1 && mallopt(M_TRIM_THRESHOLD, 64 << 20) == 1;
#endif
}

// Backs the next `expected_bytes` of the heap with transparent huge pages where the kernel
// offers them on request (THP "madvise" or "always"), from 2 MiB on.  Why: the first touch of
// each 4 KiB page is a page fault, and a solve touches its working memory for the first time
// within the solve; on the 2-core benchmark machine (a virtual machine) a fault costs about
// 8 µs, so that tdt-backward-box-1024's 17 MiB took some 3 500 faults, a quarter of its
// whole-process time.  A 2 MiB page is one fault (where the kernel has one at hand: with its
// defrag setting "madvise", the default, a fault in a marked range may compact memory first,
// which on a fragmented host costs more than it saves).  How: only under keep_freed_memory's
// policy (blocks below 32 MiB come from the heap and stay there; without it this allocation
// would be mapped, and freeing it would move glibc's own thresholds), one allocation of that
// size grows the heap's top, madvise(MADV_HUGEPAGE) marks its aligned 2 MiB pages, and
// freeing it leaves them at the top for what is allocated next.  Nothing is touched here;
// what the program then uses is faulted in 2 MiB at a time, so peak RSS rises by a few MiB at
// most.  Not below 2 MiB, where it would only round a small run's memory up; at most 28 MiB
// per call (the rest in 4 KiB pages).
inline void back_heap_with_huge_pages(std::size_t expected_bytes) {
#if defined(__GLIBC__) && defined(__linux__) && defined(MADV_HUGEPAGE) && defined(M_MMAP_THRESHOLD)
  constexpr std::size_t kHugePage = std::size_t{2} << 20;
  if (expected_bytes < kHugePage || !detail::freed_memory_kept() || detail::user_tunes_malloc()) return;
  const std::size_t bytes = std::min<std::size_t>(expected_bytes, std::size_t{28} << 20) + kHugePage;
  void* top = std::malloc(bytes);  // below the mmap threshold: from the heap, untouched but its header
  if (!top) return;
  const auto begin = reinterpret_cast<std::uintptr_t>(top);
  const std::uintptr_t first = (begin + kHugePage - 1) / kHugePage * kHugePage;
  const std::uintptr_t last = (begin + bytes) / kHugePage * kHugePage;
  // A failure (no THP in this kernel) leaves ordinary pages: only speed depends on it.
  if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
  std::free(top);  // back to the heap's top, which the trim threshold keeps
#else
  static_cast<void>(expected_bytes);
#endif
}

}  // namespace trailercert::cli
