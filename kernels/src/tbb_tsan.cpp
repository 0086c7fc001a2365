// ThreadSanitizer builds only: TBB's notifications for threading tools, forwarded to TSan.
//
// Built with TBB_USE_PROFILING_TOOLS=2 (cmake/VantageSanitizers.cmake), TBB's inline code calls
// tbb::detail::r1::call_itt_notify(releasing, p) before it spawns a task, before a finished task
// decrements its parent's reference count and before it signals a wait_context, and
// call_itt_notify(acquired, p) after the last child has decremented a node and after a wait has
// ended. libtbb.so's own definition hands them to an ITT collector (Intel Inspector's way of seeing
// TBB's synchronisation); this one, linked into the program ahead of libtbb.so, hands them to TSan.
// That makes the join visible: the caller of a parallel algorithm is ordered after every task,
// including TBB's own last writes to the wait node on the caller's stack, which no task body can
// cover. The fork (a thief ordered after the spawning thread) has no acquire notification in TBB
// 2021; vantage/kernels/tbb_parallel.hpp annotates it for the bodies Vantage passes.
#include "vantage/kernels/tbb_parallel.hpp"

#ifdef VANTAGE_TSAN_TBB
#include <oneapi/tbb/detail/_task.h>

#include <cstddef>
#include <cstdint>

namespace tbb::detail::r1 {

void call_itt_notify(int t, void* ptr) {
  switch (static_cast<d1::notify_type>(t)) {
    case d1::releasing:
      __tsan_release(ptr);
      break;
    case d1::acquired:
      __tsan_acquire(ptr);
      // The last write to a wait_context is the atomic decrement right after its releasing
      // notification: acquire the object's atomics too (each a TSan sync object of its own).
      for (std::size_t offset = sizeof(std::uint64_t); offset < sizeof(d1::wait_context);
           offset += sizeof(std::uint64_t))
        __tsan_acquire(static_cast<char*>(ptr) + offset);
      break;
    default:
      break;
  }
}

}  // namespace tbb::detail::r1
#endif
