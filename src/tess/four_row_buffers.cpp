#include "tess/four_row_buffers.h"

#if !defined(__SANITIZE_ADDRESS__)
#include <sys/mman.h>
#endif

#include <cstring>
#include <mutex>
#include <new>

namespace fdtess {
namespace {

constexpr std::size_t kBytes = 8 * FourRowBuffers::kStride * sizeof(Vec3r);

// Storage only, no values: a row's Vec3r are made by writing them.
void* map_set() {
#if defined(__SANITIZE_ADDRESS__)
  return ::operator new(kBytes);
#else
  void* p = mmap(nullptr, kBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
  madvise(p, kBytes, MADV_NOHUGEPAGE);  // a hint: where it is refused, the pages stay as they are
  return p;
#endif
}

// The sets no worker holds, as a list through their own first bytes, so that giving one back
// allocates nothing and cannot fail. Made once and never destroyed, so that a worker that
// outlives the program's static objects can still give its set back.
struct Pool {
  std::mutex mutex;
  void* first_free = nullptr;
};
Pool& pool() {
  static Pool* const instance = new Pool;
  return *instance;
}

}  // namespace

FourRowBuffers::FourRowBuffers() {
  {
    Pool& p = pool();
    const std::lock_guard lock(p.mutex);
    if (void* set = p.first_free) {
      std::memcpy(&p.first_free, set, sizeof p.first_free);
      storage_ = static_cast<Vec3r*>(set);
      return;
    }
  }
  storage_ = static_cast<Vec3r*>(map_set());
}

FourRowBuffers::~FourRowBuffers() {
  Pool& p = pool();
  const std::lock_guard lock(p.mutex);
  std::memcpy(static_cast<void*>(storage_), &p.first_free, sizeof p.first_free);
  p.first_free = storage_;
}

}  // namespace fdtess
