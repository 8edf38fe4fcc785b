#pragma once
// The program's memory allocator: mimalloc, asked for transparent huge pages (allocator.cpp says
// why). Sanitizer builds keep their runtime's allocator and this does nothing.

namespace fdtess::cli {

// Call first in main(), before the input is read.
void configure_allocator();

// Call once the control mesh and the tessellator's set-up are built, before the output: the
// main thread's first segment, on huge pages while loading, takes ordinary pages for what it
// first touches from here on (allocator.cpp says why). An asset's conversion, which loads and
// tessellates its primitives in turn, does not call it and stays on huge pages.
void end_of_loading();

}  // namespace fdtess::cli
