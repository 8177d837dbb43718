// How the command-line tools ask glibc's malloc to keep freed memory: a process-wide policy, so it
// is set by each main(), never by a library.
#pragma once

#include <cstdlib>  // defines __GLIBC__ on glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace trailercert::cli {

// Keeps blocks of up to 32 MiB on the heap and does not return the heap's top to the system
// until 64 MiB of it are free.  The SDP solver allocates and frees its n×n temporaries (LAPACK
// workspaces, products) every iteration; with glibc's defaults those above 128 KiB are mapped
// and unmapped each time and so faulted in again page by page: on SDPLIB's gpp100 this took
// 3206 page faults and 164 ms a solve against 954 and 139 ms with this policy (docs/sdp.md).
// Peak memory rises by 1–5 % on those files (gpp100 10.9 → 11.5 MiB): freed blocks are kept, not
// returned, and the next iteration reuses them.
inline void keep_freed_memory() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest allowed value on 64-bit
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
#endif
}

}  // namespace trailercert::cli
