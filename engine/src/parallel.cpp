// ThreadArena over tbb::task_arena.
#include "vantage/engine/parallel.hpp"

#include <tbb/task_arena.h>

#include <string>
#include <thread>

#if defined(__SSE__) || defined(_M_X64)
#include <pmmintrin.h>
#include <xmmintrin.h>
#define VANTAGE_HAVE_SSE_CSR 1
#endif

#include "vantage/kernels/error.hpp"
#include "vantage/kernels/tbb_parallel.hpp"

namespace vantage {

struct ThreadArena::Impl {
  explicit Impl(int n) : arena(n) {}
  tbb::task_arena arena;
};

ThreadArena::ThreadArena(int threads) {
  if (threads > 1024) throw InputError("thread count " + std::to_string(threads) + " is larger than 1024");
  if (threads <= 0) threads = static_cast<int>(tbb::this_task_arena::max_concurrency());
  if (threads <= 0) threads = 1;
  threads_ = threads;
  impl_ = std::make_unique<Impl>(threads_);
}

ThreadArena::~ThreadArena() = default;

void ThreadArena::run(TaskBase& task) {
  par::execute(impl_->arena, [&task] { task.call(); });
}

void enableFlushDenormals() noexcept {
#ifdef VANTAGE_HAVE_SSE_CSR
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
#endif
}

}  // namespace vantage
