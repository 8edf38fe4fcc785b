#pragma once
// Work made in parallel and used in order, in bounded memory: the shape of every parallel
// stage of fdtess (tessellating rows, encoding indices), on a oneTBB pipeline.
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include <cstddef>
#include <vector>

#include "util/cache_line.h"

namespace fdtess {

// next(item) fills the next item (serially, in order; false when there is no more),
// make(item) runs on any of `threads` threads, use(item) runs in item order, one at a time.
// Two items per thread are in flight; they are reused slots, so after the first round nothing
// is allocated and memory stays bounded whatever the amount of work. Exceptions from any stage
// stop the pipeline and reach the caller.
template <class Item, class Next, class Make, class Use>
void ordered_pipeline(int threads, Next&& next, Make&& make, Use&& use) {
  const std::size_t slots = 2 * static_cast<std::size_t>(threads < 1 ? 1 : threads);
  // A slot to a cache line or more: the serial stages fill one slot while a worker reads or
  // writes the next, and neighbours on one line would pass it between the cores (false
  // sharing).
  struct alignas(kCacheLine) Slot {
    Item item;
  };
  std::vector<Slot> items(slots);
  std::size_t count = 0;
  tbb::task_arena arena(threads < 1 ? 1 : threads);
  arena.execute([&] {
    tbb::parallel_pipeline(
        slots,
        tbb::make_filter<void, Item*>(tbb::filter_mode::serial_in_order,
                                      [&](tbb::flow_control& fc) -> Item* {
                                        // Items finish in order, so slot k % slots is free
                                        // again when item k starts.
                                        Item* item = &items[count++ % slots].item;
                                        if (!next(*item)) {
                                          fc.stop();
                                          return nullptr;
                                        }
                                        return item;
                                      }) &
            tbb::make_filter<Item*, Item*>(tbb::filter_mode::parallel,
                                           [&](Item* item) {
                                             make(*item);
                                             return item;
                                           }) &
            tbb::make_filter<Item*, void>(tbb::filter_mode::serial_in_order,
                                          [&](Item* item) { use(*item); }));
  });
}

}  // namespace fdtess
