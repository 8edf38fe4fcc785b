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
//
// mimalloc takes the main thread's first segment (32 MiB) while the program's static objects are
// made, before configure_allocator() can set the option, and loading fills that segment first. Left
// on 4 KiB pages, loading 200,934 faces (`fdtess info`) took 6,159 page faults and 131 to 137 ms;
// with the segment advised here too, 355 faults and 75 to 83 ms (perf stat, 10 runs, twice). But on
// huge pages a run's memory grows in steps of 2 MiB, and a step can fall between two depths of the
// same input: with the whole segment huge, small creased meshes took up to 2.1 MiB more at depth 8
// than at depth 2, against at most 1.4 MiB on small pages. So end_of_loading() leaves the segment's
// untouched pages to ordinary pages: what loading made huge stays huge, and the few MiB of buffers,
// plan tables and templates that the tessellation adds grow by the page, as before. The price is
// the unused part of loading's huge pages: up to 5 MiB more for a whole run (4.8 MiB on 200,934
// faces, 0 to 4.4 on small meshes).
#include "allocator.h"

#if FDTESS_MIMALLOC
#include <mimalloc.h>
#include <sys/mman.h>

#include <cstdint>
#include <cstdio>
#endif

namespace fdtess::cli {

#if FDTESS_MIMALLOC
namespace {

struct AddressRange {
  std::uintptr_t begin = 0, end = 0;
};

// The main thread's first segment of mimalloc: the mapping that held it at start-up.
AddressRange first_segment;

// The mapping of this process that holds `address`, from /proc/self/maps; empty if none is
// found (no /proc).
AddressRange mapping_holding(const void* address) {
  const auto a = reinterpret_cast<std::uintptr_t>(address);
  AddressRange found;
  if (std::FILE* maps = std::fopen("/proc/self/maps", "r")) {
    char line[512];
    unsigned long begin = 0, end = 0;
    while (std::fgets(line, sizeof line, maps))
      if (std::sscanf(line, "%lx-%lx", &begin, &end) == 2 && begin <= a && a < end) {
        found = {begin, end};
        break;
      }
    std::fclose(maps);
  }
  return found;
}

// A hint only: where the kernel refuses it, pages stay as they are.
void advise(const AddressRange& range, int advice) {
  if (range.end > range.begin)
    madvise(reinterpret_cast<void*>(range.begin), range.end - range.begin, advice);
}

}  // namespace
#endif

void configure_allocator() {
#if FDTESS_MIMALLOC
  mi_option_set_enabled(mi_option_large_os_pages, true);
  constexpr long kKeepMilliseconds = 1000 * 1000;  // longer than the stages that reuse memory
  mi_option_set(mi_option_decommit_delay, kKeepMilliseconds);
  mi_option_set(mi_option_segment_decommit_delay, kKeepMilliseconds);
  // mimalloc took this segment while the program's static objects were made, before the
  // option above was set, so it was not advised; a small block lies in it.
  void* probe = mi_malloc(1);
  first_segment = mapping_holding(probe);
  mi_free(probe);
  advise(first_segment, MADV_HUGEPAGE);
#endif
}

void end_of_loading() {
#if FDTESS_MIMALLOC
  advise(first_segment, MADV_NOHUGEPAGE);
#endif
}

}  // namespace fdtess::cli
