// Thread control for every parallel part of Vantage. All parallel work runs inside a ThreadArena
// so a caller's thread count (the CLI's --threads, an embedder's budget) is respected without a
// process-wide setting, and results never depend on it: kernels partition work into fixed chunks
// and combine them in a fixed order (SPEC §5).
#pragma once

#include <memory>
#include <utility>

namespace vantage {

/// A TBB task arena with a fixed number of worker slots.
/// \note Threading guarantees: execute() may be called from several threads; each call blocks
/// until its work is done. The arena must outlive the calls.
class ThreadArena {
 public:
  /// threads <= 0 means all hardware threads. Throws vantage::InputError for threads > 1024.
  explicit ThreadArena(int threads = 0);
  ~ThreadArena();
  ThreadArena(const ThreadArena&) = delete;
  ThreadArena& operator=(const ThreadArena&) = delete;

  [[nodiscard]] int threads() const noexcept { return threads_; }

  /// Runs f inside the arena (TBB parallel algorithms called by f use at most threads() threads).
  template <class F>
  void execute(F&& f) {
    Task<F> task(std::forward<F>(f));
    run(task);
  }

 private:
  struct TaskBase {
    virtual ~TaskBase() = default;
    virtual void call() = 0;
  };
  template <class F>
  struct Task final : TaskBase {
    explicit Task(F&& f) : f_(std::forward<F>(f)) {}
    void call() override { f_(); }
    F f_;
  };
  void run(TaskBase& task);

  struct Impl;
  std::unique_ptr<Impl> impl_;
  int threads_ = 1;
};

/// Sets flush-to-zero and denormals-are-zero on the calling thread (Embree's recommendation; avoids
/// the slow path for denormal visibilities deep in a ray). Called by every Vantage worker.
void enableFlushDenormals() noexcept;

}  // namespace vantage
