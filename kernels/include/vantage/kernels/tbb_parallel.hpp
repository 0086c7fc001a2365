// The TBB parallel algorithms as Vantage calls them: vantage::par::parallel_for, parallel_reduce,
// parallel_sort and execute (task_arena::execute). Every parallel call site goes through these.
//
// Exceptions. A task body that throws does not reach TBB: the wrapper catches it, keeps the
// exception of the lowest-keyed task (a blocked_range's begin(), an index), lets the tasks that
// begin after that key return at once, and rethrows after the algorithm has returned. So every call
// ends through TBB's normal join, never its cancellation path, and the exception a caller sees is
// the same for any thread count and schedule when several tasks throw (SPEC §5): the task holding
// the lowest throwing index never skips, since only a task of a lower key can make it skip.
// execute's functor is caught the same way; parallel_sort's comparator must not throw (it is called
// where no wrapper can catch, so a throw there terminates).
//
// ThreadSanitizer (GCC's -fsanitize=thread defines __SANITIZE_THREAD__, clang has
// __has_feature(thread_sanitizer)): the same wrappers also tell TSan about the ordering TBB's fork
// and join give. Debian's libtbb.so is not instrumented, so TSan sees neither the spawn of a task
// (the thread that steals it is ordered after the spawning thread) nor the end of the wait (the
// caller is ordered after every task), and reports data written before a parallel call and read in
// a task, or written in a task and read after the call, as races (docs/RELIABILITY.md). Each call
// has its own tokens:
//   fork  the caller releases it before the algorithm; each task body acquires it when it starts.
//   join  each task body releases it when it ends; the caller acquires it after the algorithm
//         returns, and so does parallel_reduce's reduction step.
//   sort  parallel_sort's comparator acquires and releases it around every comparison: the sort
//         moves elements while splitting its ranges, outside any body this header can annotate.
// Tasks acquire only the fork token, so two tasks of one call are not ordered after one another and
// a race between them is still reported; neither are two calls, from different threads or nested.
// A task has to read where its tokens are before it can acquire one: those few reads, and nothing
// else, are hidden from TSan (TaskPtr). In other builds the tokens are empty and the annotations
// compile to nothing.
//
// That orders Vantage's data. TBB's own objects need two more things in the TSan tree: its last
// writes to a wait node come after every body, and kernels/src/tbb_tsan.cpp forwards TBB's
// notifications for threading tools to TSan; a thief touches the task tree before any body runs,
// and clang's ignorelist (cmake/tsan_ignorelist.txt) leaves TBB's header code uninstrumented.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/parallel_sort.h>
#include <tbb/version.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <iterator>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <type_traits>
#include <utility>

#if defined(__SANITIZE_THREAD__)
#define VANTAGE_TSAN_TBB 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define VANTAGE_TSAN_TBB 1
#endif
#endif

#ifdef VANTAGE_TSAN_TBB
#include <sanitizer/tsan_interface.h>

// The dynamic annotations of the TSan runtime (GCC's and clang's): the calling thread ignores its
// memory accesses between Begin and End (reads and writes both, in TSan).
extern "C" void AnnotateIgnoreReadsBegin(const char* file, int line);
extern "C" void AnnotateIgnoreReadsEnd(const char* file, int line);
#endif

namespace vantage::par {

namespace detail {

// ---- TSan annotations (empty outside TSan) --------------------------------------------------

#ifdef VANTAGE_TSAN_TBB
struct Tokens {
  char fork = 0, join = 0, sort = 0;
};
inline void acquire(const char& token) noexcept { __tsan_acquire(const_cast<char*>(&token)); }
inline void release(const char& token) noexcept { __tsan_release(const_cast<char*>(&token)); }
inline void acquireFork(const Tokens& t) noexcept { acquire(t.fork); }
inline void releaseFork(const Tokens& t) noexcept {
  release(t.fork);
  release(t.sort);
}
inline void acquireJoin(const Tokens& t) noexcept {
  acquire(t.join);
  acquire(t.sort);
}
inline void releaseJoin(const Tokens& t) noexcept { release(t.join); }
inline void acquireSort(const Tokens& t) noexcept { acquire(t.sort); }
inline void releaseSort(const Tokens& t) noexcept { release(t.sort); }

/// A pointer that a task reads before it has acquired the fork token, so before anything orders it
/// after the thread that wrote the pointer: the caller (the object may sit on the caller's stack, in
/// memory the caller wrote before for other things) or the thread that copied the body for TBB. TSan
/// is told to ignore these reads and the copies' writes (and only these): they are ordered by TBB
/// itself, and everything the task reads through the pointer comes after the acquire.
template <class T>
class TaskPtr {
 public:
  explicit TaskPtr(T* p) noexcept : p_(p) {}
  TaskPtr(const TaskPtr& other) noexcept {
    IgnoreAccesses ignore;
    __atomic_store_n(&p_, __atomic_load_n(&other.p_, __ATOMIC_RELAXED), __ATOMIC_RELAXED);
  }
  TaskPtr& operator=(const TaskPtr&) = delete;
  [[nodiscard]] T* get() const noexcept {
    IgnoreAccesses ignore;
    return __atomic_load_n(&p_, __ATOMIC_RELAXED);
  }
  T& operator*() const noexcept { return *get(); }
  T* operator->() const noexcept { return get(); }

 private:
  struct IgnoreAccesses {
    IgnoreAccesses() noexcept { AnnotateIgnoreReadsBegin(__FILE__, __LINE__); }
    ~IgnoreAccesses() { AnnotateIgnoreReadsEnd(__FILE__, __LINE__); }
    IgnoreAccesses(const IgnoreAccesses&) = delete;
    IgnoreAccesses& operator=(const IgnoreAccesses&) = delete;
  };
  T* p_;
};
#else
struct Tokens {};
inline void acquireFork(const Tokens&) noexcept {}
inline void releaseFork(const Tokens&) noexcept {}
inline void acquireJoin(const Tokens&) noexcept {}
inline void releaseJoin(const Tokens&) noexcept {}
inline void acquireSort(const Tokens&) noexcept {}
inline void releaseSort(const Tokens&) noexcept {}

template <class T>
class TaskPtr {
 public:
  explicit TaskPtr(T* p) noexcept : p_(p) {}
  [[nodiscard]] T* get() const noexcept { return p_; }
  T& operator*() const noexcept { return *p_; }
  T* operator->() const noexcept { return p_; }

 private:
  T* p_;
};
#endif

/// The caller's side of one call: releases fork on construction, acquires join on every way out.
class ForkJoin {
 public:
  ForkJoin() noexcept { releaseFork(tokens_); }
  ~ForkJoin() { join(); }
  /// Acquires join (and sort) now: before the caller reads what the tasks wrote into a result that
  /// is still inside the call (parallel_reduce's body, execute's return value, the error).
  void join() const noexcept { acquireJoin(tokens_); }
  ForkJoin(const ForkJoin&) = delete;
  ForkJoin& operator=(const ForkJoin&) = delete;
  [[nodiscard]] const Tokens* tokens() const noexcept { return &tokens_; }

 private:
  Tokens tokens_;
};

/// A task body's side: acquires fork on entry, releases join on every way out.
class TaskScope {
 public:
  explicit TaskScope(const Tokens& t) noexcept : t_(t) { acquireFork(t_); }
  ~TaskScope() { releaseJoin(t_); }
  TaskScope(const TaskScope&) = delete;
  TaskScope& operator=(const TaskScope&) = delete;

 private:
  const Tokens& t_;
};

// ---- Exceptions ------------------------------------------------------------------------------

/// The exception of one call's lowest-keyed failing task. Tasks record what they throw; a task
/// whose key lies above a recorded one is skipped (its exception, if any, would not be the one
/// rethrown); the caller rethrows after the algorithm has returned.
template <class Key>
class FirstError {
 public:
  /// Whether a task beginning at `key` may be left undone.
  [[nodiscard]] bool skip(const Key& key) const {
    if (!failed_.load(std::memory_order_acquire)) return false;
    std::lock_guard<std::mutex> lock(mutex_);
    return *lowest_ < key;
  }
  void record(const Key& key, std::exception_ptr error) noexcept {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!lowest_ || key < *lowest_) {
      lowest_.emplace(key);
      error_ = std::move(error);
    }
    failed_.store(true, std::memory_order_release);
  }
  /// After the join: the recorded exception, if any.
  void rethrow() const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (error_) std::rethrow_exception(error_);
  }

 private:
  mutable std::mutex mutex_;
  std::atomic<bool> failed_{false};
  std::optional<Key> lowest_;
  std::exception_ptr error_;
};

/// Where a task's work begins: the order in which FirstError ranks exceptions. The ranges that
/// Vantage's call sites pass (and parallel_sort's) are listed; another range type fails to compile
/// here until it is given its key.
template <class Value>
Value taskKey(const tbb::blocked_range<Value>& r) {
  return r.begin();
}
template <class RandomIt, class Compare>
RandomIt taskKey(const tbb::detail::d1::quick_sort_range<RandomIt, Compare>& r) {
  return r.begin;
}
template <class Index, std::enable_if_t<std::is_integral_v<Index>, int> = 0>
Index taskKey(Index i) {
  return i;
}

template <class Arg>
using KeyOf = std::decay_t<decltype(taskKey(std::declval<const std::decay_t<Arg>&>()))>;

/// parallel_for's body (a range or an index).
template <class Body, class Key>
class ForBody {
 public:
  ForBody(const Body& body, FirstError<Key>* errors, const Tokens* t) noexcept
      : body_(&body), errors_(errors), tokens_(t) {}
  template <class Arg>
  void operator()(Arg&& arg) const {
    TaskScope scope(*tokens_);
    const Key key = taskKey(std::as_const(arg));
    FirstError<Key>& errors = *errors_;
    if (errors.skip(key)) return;
    try {
      (*body_)(std::forward<Arg>(arg));
    } catch (...) {
      errors.record(key, std::current_exception());
    }
  }

 private:
  TaskPtr<const Body> body_;
  TaskPtr<FirstError<Key>> errors_;
  TaskPtr<const Tokens> tokens_;
};

/// parallel_reduce's functional form as an imperative body, as TBB's lambda_reduce_body does it:
/// its splitting constructor copies the identity on the thief's thread before any task body runs
/// (while the left body may still be running: it reads only what never changes). A body whose copy
/// of the identity threw has no value: it records that exception at the key of its first range and
/// runs nothing, and a join with it leaves the joined body without a value too.
template <class Range, class Value, class RealBody, class Reduction>
class ReduceBody {
 public:
  using Key = KeyOf<Range>;

  ReduceBody(const Value& identity, const RealBody& body, const Reduction& reduction,
             FirstError<Key>* errors, const Tokens* t)
      : identity_(&identity), body_(&body), reduction_(&reduction), errors_(errors), tokens_(t),
        after_fork_(*t), value_(identity) {}
  ReduceBody(ReduceBody& left, tbb::split)
      : identity_(left.identity_),
        body_(left.body_),
        reduction_(left.reduction_),
        errors_(left.errors_),
        tokens_(left.tokens_),
        after_fork_(*tokens_),
        value_(copyIdentity(*identity_, copy_error_)) {}
  ReduceBody(const ReduceBody&) = delete;
  ReduceBody& operator=(const ReduceBody&) = delete;

  void operator()(Range& range) {
    TaskScope scope(*tokens_);
    const Key key = taskKey(std::as_const(range));
    if (!first_key_) first_key_.emplace(key);
    FirstError<Key>& errors = *errors_;
    if (copy_error_) {
      errors.record(key, std::move(copy_error_));
      copy_error_ = nullptr;
    }
    if (!value_ || errors.skip(key)) return;
    try {
      *value_ = (*body_)(range, std::as_const(*value_));
    } catch (...) {
      errors.record(key, std::current_exception());
    }
  }
  void join(ReduceBody& rhs) {
    acquireJoin(*tokens_);
    if (!rhs.value_) {
      value_.reset();
    } else if (value_) {
      try {
        *value_ = (*reduction_)(std::as_const(*value_), std::as_const(*rhs.value_));
      } catch (...) {
        // Both sides have run a range before they are joined: the right one's first key ranks it.
        const std::optional<Key>& key = rhs.first_key_ ? rhs.first_key_ : first_key_;
        if (key) errors_->record(*key, std::current_exception());
        value_.reset();
      }
    }
    if (!first_key_) first_key_ = rhs.first_key_;
    releaseJoin(*tokens_);
  }
  /// The reduced value, after the join and once no error was recorded.
  [[nodiscard]] Value take() {
    if (!value_) throw std::runtime_error("vantage::par::parallel_reduce: the reduction lost its value");
    return std::move(*value_);
  }

 private:
  static std::optional<Value> copyIdentity(const Value& identity, std::exception_ptr& error) noexcept {
    try {
      return std::optional<Value>(identity);
    } catch (...) {
      error = std::current_exception();
      return std::nullopt;
    }
  }

  TaskPtr<const Value> identity_;
  TaskPtr<const RealBody> body_;
  TaskPtr<const Reduction> reduction_;
  TaskPtr<FirstError<Key>> errors_;
  TaskPtr<const Tokens> tokens_;
  // The members below are the first plain writes of a body the thief constructs, in memory of TBB's
  // node pool that another thread used last (a body of an earlier call, destroyed by its caller):
  // they come after the fork token is acquired, which orders them after that caller.
  struct AfterFork {
    explicit AfterFork(const Tokens& t) noexcept { acquireFork(t); }
  } after_fork_;
  std::exception_ptr copy_error_;  // before value_: set while value_ is initialised
  std::optional<Key> first_key_;   // the first range this body ran
  std::optional<Value> value_;
};

/// parallel_sort's comparator: every comparison between the acquire and the release of one token.
/// noexcept: a comparator's exception would leave through TBB's range splitting, where nothing
/// catches it for the caller.
template <class Compare>
class SortCompare {
 public:
  SortCompare(const Compare& comp, const Tokens* t) noexcept : comp_(&comp), tokens_(t) {}
  template <class A, class B>
  bool operator()(const A& a, const B& b) const noexcept {
    const Tokens& t = *tokens_;
    acquireSort(t);
    const bool less = (*comp_)(a, b);
    releaseSort(t);
    return less;
  }

 private:
  TaskPtr<const Compare> comp_;
  TaskPtr<const Tokens> tokens_;
};

/// execute()'s functor: task_arena::execute may hand it to a worker thread (when the arena has no
/// free slot for the caller), through the library. Its exception is kept for the caller.
template <class F>
class ArenaTask {
 public:
  ArenaTask(F& f, std::exception_ptr* error, const Tokens* t) noexcept : f_(&f), error_(error), tokens_(t) {}
  void operator()() const {
    TaskScope scope(*tokens_);
    try {
      (*f_)();
    } catch (...) {
      *error_ = std::current_exception();
    }
  }

 private:
  TaskPtr<F> f_;
  TaskPtr<std::exception_ptr> error_;
  TaskPtr<const Tokens> tokens_;
};

template <class T>
inline constexpr bool kIsIndex = std::is_integral_v<std::decay_t<T>>;

template <class Key, class Run>
void forCall(Run&& run) {
  FirstError<Key> errors;
  {
    ForkJoin fj;
    run(&errors, fj.tokens());
  }  // joined
  errors.rethrow();
}

}  // namespace detail

/// tbb::parallel_for(range, body[, partitioner][, context]).
template <class Range, class Body, class... Rest, std::enable_if_t<!detail::kIsIndex<Range>, int> = 0>
void parallel_for(const Range& range, const Body& body, Rest&&... rest) {
  using Key = detail::KeyOf<Range>;
  detail::forCall<Key>([&](detail::FirstError<Key>* errors, const detail::Tokens* tokens) {
    tbb::parallel_for(range, detail::ForBody<Body, Key>(body, errors, tokens), std::forward<Rest>(rest)...);
  });
}

/// tbb::parallel_for(first, last, f[, partitioner][, context]).
template <class Index, class F, class... Rest,
          std::enable_if_t<detail::kIsIndex<Index> && !detail::kIsIndex<F>, int> = 0>
void parallel_for(Index first, Index last, const F& f, Rest&&... rest) {
  detail::forCall<Index>([&](detail::FirstError<Index>* errors, const detail::Tokens* tokens) {
    tbb::parallel_for(first, last, detail::ForBody<F, Index>(f, errors, tokens), std::forward<Rest>(rest)...);
  });
}

/// tbb::parallel_for(first, last, step, f[, partitioner][, context]).
template <class Index, class F, class... Rest, std::enable_if_t<detail::kIsIndex<Index>, int> = 0>
void parallel_for(Index first, Index last, Index step, const F& f, Rest&&... rest) {
  detail::forCall<Index>([&](detail::FirstError<Index>* errors, const detail::Tokens* tokens) {
    tbb::parallel_for(first, last, step, detail::ForBody<F, Index>(f, errors, tokens),
                      std::forward<Rest>(rest)...);
  });
}

/// tbb::parallel_reduce(range, identity, real_body, reduction[, partitioner][, context]), the
/// functional form. An exception of a body (or of the reduction, or of a copy of the identity) is
/// rethrown after the reduction has ended.
template <class Range, class Value, class RealBody, class Reduction, class... Rest>
Value parallel_reduce(const Range& range, const Value& identity, const RealBody& real_body,
                      const Reduction& reduction, Rest&&... rest) {
  using Body = detail::ReduceBody<Range, Value, RealBody, Reduction>;
  detail::FirstError<typename Body::Key> errors;
  detail::ForkJoin fj;
  Body body(identity, real_body, reduction, &errors, fj.tokens());
  tbb::parallel_reduce(range, body, std::forward<Rest>(rest)...);
  fj.join();  // before the result is read, not only at the scope's end
  errors.rethrow();
  return body.take();
}

/// tbb::parallel_sort(begin, end[, comp]), on oneTBB 2021's own ranges and bodies
/// (tbb::detail::d1), but with the pretest for sorted input written here: TBB's cancels its tasks
/// when it meets an unsorted pair, and no call of this header takes TBB's cancellation path. The
/// same sort, so the same order, as tbb::parallel_sort. The comparator must not throw.
template <class RandomIt, class Compare>
void parallel_sort(RandomIt begin, RandomIt end, const Compare& comp) {
  static_assert(TBB_VERSION_MAJOR == 2021, "parallel_sort follows oneTBB 2021's parallel_sort.h");
  constexpr std::ptrdiff_t kMinParallelSize = 500;  // tbb::parallel_sort's
  constexpr int kSerialCutoff = 9;                  // parallel_quick_sort's
  if (!(end > begin)) return;
  if (end - begin < kMinParallelSize) {
    std::sort(begin, end, comp);
    return;
  }
  detail::ForkJoin fj;
  using Cmp = detail::SortCompare<Compare>;
  const Cmp cmp(comp, fj.tokens());
  namespace d1 = tbb::detail::d1;
  const auto sort = [&] {
    par::parallel_for(d1::quick_sort_range<RandomIt, Cmp>(begin, static_cast<std::size_t>(end - begin), cmp),
                      d1::quick_sort_body<RandomIt, Cmp>(), tbb::auto_partitioner());
  };
  RandomIt k = begin;
  for (; k != begin + kSerialCutoff; ++k) {
    if (cmp(*(k + 1), *k)) {
      sort();
      return;
    }
  }
  // Is [k, end) sorted? Chunks after an unsorted pair's chunk return at once.
  std::atomic<bool> unsorted{false};
  par::parallel_for(tbb::blocked_range<RandomIt>(k + 1, end), [&](const tbb::blocked_range<RandomIt>& r) {
    std::size_t n = 0;
    for (RandomIt i = r.begin(); i != r.end(); ++i, ++n) {
      if (n % 64 == 0 && unsorted.load(std::memory_order_relaxed)) return;  // TBB's pretest's stride
      if (cmp(*i, *(i - 1))) {
        unsorted.store(true, std::memory_order_relaxed);
        return;
      }
    }
  });
  if (unsorted.load(std::memory_order_relaxed)) sort();
}

template <class RandomIt>
void parallel_sort(RandomIt begin, RandomIt end) {
  par::parallel_sort(begin, end, std::less<typename std::iterator_traits<RandomIt>::value_type>());
}

/// arena.execute(f). The result is stored by the task and read by the caller after the join (the
/// task may run on a worker thread, and task_arena::execute reads its result before returning);
/// f's exception is rethrown after the join.
template <class Arena, class F>
decltype(auto) execute(Arena& arena, F&& f) {
  using Result = decltype(f());
  std::exception_ptr error;
  detail::ForkJoin fj;
  if constexpr (std::is_void_v<Result>) {
    arena.execute(detail::ArenaTask<std::remove_reference_t<F>>(f, &error, fj.tokens()));
    fj.join();
    if (error) std::rethrow_exception(error);
  } else if constexpr (std::is_reference_v<Result>) {
    std::remove_reference_t<Result>* result = nullptr;
    auto run = [&] { result = &f(); };
    arena.execute(detail::ArenaTask<decltype(run)>(run, &error, fj.tokens()));
    fj.join();
    if (error) std::rethrow_exception(error);
    return static_cast<Result>(*result);
  } else {
    std::optional<Result> result;
    auto run = [&] { result.emplace(f()); };
    arena.execute(detail::ArenaTask<decltype(run)>(run, &error, fj.tokens()));
    fj.join();
    if (error) std::rethrow_exception(error);
    return Result(std::move(*result));
  }
}

/// Callbacks that another library runs on its own TBB tasks, as Embree's BVH build calls a user
/// geometry's bounds function: that library's fork and join are as invisible to TSan as TBB's, and
/// no wrapper of this header sits on them. The tokens live in the callbacks' user data (taking
/// their address reads nothing); the caller holds a CallbackFork across the library call, and each
/// callback opens a CallbackScope first. Nothing outside TSan.
struct CallbackTokens {
  detail::Tokens tokens;
};

/// The caller's side: releases fork on construction, acquires join on destruction.
class CallbackFork {
 public:
  explicit CallbackFork(const CallbackTokens& t) noexcept : t_(t.tokens) { detail::releaseFork(t_); }
  ~CallbackFork() { detail::acquireJoin(t_); }
  CallbackFork(const CallbackFork&) = delete;
  CallbackFork& operator=(const CallbackFork&) = delete;

 private:
  const detail::Tokens& t_;
};

/// A callback's side: acquires fork on construction, releases join on destruction.
class CallbackScope {
 public:
  explicit CallbackScope(const CallbackTokens& t) noexcept : scope_(t.tokens) {}

 private:
  detail::TaskScope scope_;
};

}  // namespace vantage::par
