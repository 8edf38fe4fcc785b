// Why the program links mimalloc and asks it for huge pages.
//
// The control mesh of a large input (the soup, CGAL's Surface_mesh, the quad mesh) is a few
// dozen arrays of many megabytes, built once and then read at random by every worker; each
// worker also fills and drains its output chunks over and over. On 4 KiB pages, building the
// mesh costs a page fault per 4 KiB (about a third of the time to read and build a 200k-face
// mesh, measured with perf) and every later read risks a TLB miss. With transparent huge pages
// both costs fall, and `-j 2` gains the most (docs/PERFORMANCE.md has the numbers).
//
// glibc's malloc can do the same only through the glibc.malloc.hugetlb tunable, which is read
// from the environment before main() runs. mimalloc takes the same request at run time: with
// large OS pages on, it asks for its segments with madvise(MADV_HUGEPAGE), which the kernel's
// default "madvise" setting honours. Where huge pages are off or unavailable the request is
// refused and mimalloc goes on with ordinary pages. Linking the library is what replaces malloc
// and operator new for the whole process (CMakeLists.txt links it to the program only, not to
// the test programs or bench/tessellate, which keep the system allocator).
//
// Freed memory is also kept, not handed back to the system after mimalloc's usual delay of
// 25 ms (500 ms for whole segments). Reading and building the control mesh free arrays that the
// next stage allocates again (vectors that grow, the soup once the mesh is built); handed
// back, each page returns through a fresh page fault, which on a virtual machine is the
// costliest part of the serial stages. Kept, a 200k-face run up to its first output takes
// 7,420 page faults instead of 8,935 (perf stat, 10 runs each: 239 and 240 ms of CPU against
// 355 and 257 ms, on a noisy machine), for 1.1 MiB more peak memory (84.3 MiB instead of 83.2).
// A run ends when its output is written, so what it keeps is not held for long.
#include "allocator.h"

#if FDTESS_MIMALLOC
#include <mimalloc.h>
#endif

namespace fdtess::cli {

void configure_allocator() {
#if FDTESS_MIMALLOC
  mi_option_set_enabled(mi_option_large_os_pages, true);
  constexpr long kKeepMilliseconds = 1000 * 1000;  // longer than the stages that reuse memory
  mi_option_set(mi_option_decommit_delay, kKeepMilliseconds);
  mi_option_set(mi_option_segment_decommit_delay, kKeepMilliseconds);
#endif
}

}  // namespace fdtess::cli
