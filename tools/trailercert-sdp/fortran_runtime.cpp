// The one routine of GCC's Fortran runtime that the LAPACK routines the solver calls need from
// the static front end's OpenBLAS archive (tools/CMakeLists.txt, TRAILERCERT_SDP_FRONT_BLAS):
// they build the option strings they pass to ILAENV (SIDE // TRANS in DORMTR, DORMQL, DORMQR)
// by it. (Other routines of the archive, which the solver does not call, need _gfortran_etime.)
//
// Why not libgfortran.a: its constructor opens the preconnected units and its destructor closes
// them, and in a static executable that destructor called a null function (the weak thread
// hooks of its unit locks), a SIGSEGV at every exit; it also cost every run its start-up. If
// another OpenBLAS build needs more of the runtime, the configure check (a static link of the
// archive with this file) fails, and the front end hands BLAS problems over as without the
// archive.
#include <cstddef>
#include <cstring>

// dest(1:dest_length) = first(1:first_length) // second(1:second_length), by Fortran's rule for
// assigning to a fixed-length string: cut off at dest_length, or padded with blanks up to it.
// The lengths are gfortran's hidden character lengths, size_t since GCC 8.
extern "C" void _gfortran_concat_string(std::size_t dest_length, char* dest, std::size_t first_length, const char* first,
                                        std::size_t second_length, const char* second) {
  const std::size_t from_first = first_length < dest_length ? first_length : dest_length;
  std::memcpy(dest, first, from_first);
  const std::size_t room = dest_length - from_first;
  const std::size_t from_second = second_length < room ? second_length : room;
  std::memcpy(dest + from_first, second, from_second);
  std::memset(dest + from_first + from_second, ' ', room - from_second);
}
