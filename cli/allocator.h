#pragma once
// The program's memory allocator: mimalloc, asked for transparent huge pages (allocator.cpp says
// why). Sanitizer builds keep their runtime's allocator and this does nothing.

namespace fdtess::cli {

// Call first in main(), before the input is read: only memory taken afterwards is affected.
void configure_allocator();

}  // namespace fdtess::cli
