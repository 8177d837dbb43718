// How the command-line tools ask glibc's malloc to keep freed memory: a process-wide policy, so it
// is set by each main(), never by a library.
#pragma once

#include <cstdlib>  // defines __GLIBC__ on glibc; std::getenv

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace trailercert::cli {

// Keeps blocks of up to 32 MiB on the heap and does not return the heap's top to the system
// until 64 MiB of it are free.  The SDP solver allocates and frees its n×n temporaries (LAPACK
// workspaces, products) every iteration; with glibc's defaults those above 128 KiB are mapped
// and unmapped each time and so faulted in again page by page: on SDPLIB's gpp100 this took
// 3206 page faults and 164 ms a solve against 954 and 139 ms with this policy (docs/sdp.md).
// The cost: memory freed stays with the process, up to 64 MiB at the heap's top plus what is
// free below it; peak RSS rose 1–5 % on the SDPLIB files (gpp100 10.9 → 11.5 MiB).  A user's
// own setting (GLIBC_TUNABLES, MALLOC_MMAP_THRESHOLD_, MALLOC_TRIM_THRESHOLD_) is left alone.
inline void keep_freed_memory() {
#if defined(__GLIBC__) && defined(M_MMAP_THRESHOLD) && defined(M_TRIM_THRESHOLD)
  if (std::getenv("GLIBC_TUNABLES") || std::getenv("MALLOC_MMAP_THRESHOLD_") || std::getenv("MALLOC_TRIM_THRESHOLD_"))
    return;
  // 32 MiB: the largest threshold mallopt(3) documents for 64-bit systems (a failed call, as
  // on a 32-bit one, leaves glibc's default: only speed depends on it).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
#endif
}

}  // namespace trailercert::cli
