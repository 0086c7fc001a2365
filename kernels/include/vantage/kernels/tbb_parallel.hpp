// The TBB parallel algorithms as Vantage calls them: vantage::par::parallel_for, parallel_reduce,
// parallel_sort and execute (task_arena::execute). Every parallel call site goes through these.
//
// In a normal build they are TBB's own functions (using-declarations; execute is a one-line inline
// forward): no wrapper, no cost, the same results bit for bit.
//
// Under ThreadSanitizer (GCC's -fsanitize=thread defines __SANITIZE_THREAD__, clang has
// __has_feature(thread_sanitizer)) they also tell TSan about the ordering TBB's fork and join give.
// Debian's libtbb.so is not instrumented, so TSan sees neither the spawn of a task (the thread that
// steals it is ordered after the spawning thread) nor the end of the wait (the caller is ordered
// after every task), and reports data written before a parallel call and read in a task, or written
// in a task and read after the call, as races (docs/RELIABILITY.md). Each call has its own tokens:
//   fork  the caller releases it before the algorithm; each task body acquires it when it starts.
//   join  each task body releases it when it ends (also when it throws); the caller acquires it
//         after the algorithm returns (or throws), and so does parallel_reduce's reduction step.
//   sort  parallel_sort's comparator acquires and releases it around every comparison: the sort
//         moves elements while splitting its ranges, outside any body this header can annotate.
// Tasks acquire only the fork token, so two tasks of one call are not ordered after one another and
// a race between them is still reported; neither are two calls, from different threads or nested.
//
// A task has to read where its tokens are before it can acquire one: those few reads, and nothing
// else, are hidden from TSan (TaskPtr).
//
// That orders Vantage's data. TBB's own objects need two more things in the TSan tree: its last
// writes to a wait node come after every body, and kernels/src/tbb_tsan.cpp forwards TBB's
// notifications for threading tools to TSan; a thief touches the task tree before any body runs,
// and clang's ignorelist (cmake/tsan_ignorelist.txt) leaves TBB's header code uninstrumented.
#pragma once

#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/parallel_sort.h>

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
#include <tbb/version.h>

#include <algorithm>
#include <iterator>
#include <optional>
#include <type_traits>

// The dynamic annotations of the TSan runtime (GCC's and clang's): the calling thread ignores its
// memory accesses between Begin and End (reads and writes both, in TSan).
extern "C" void AnnotateIgnoreReadsBegin(const char* file, int line);
extern "C" void AnnotateIgnoreReadsEnd(const char* file, int line);
#endif

namespace vantage::par {

#ifndef VANTAGE_TSAN_TBB

using tbb::parallel_for;
using tbb::parallel_reduce;
using tbb::parallel_sort;

/// arena.execute(f).
template <class Arena, class F>
inline decltype(auto) execute(Arena& arena, F&& f) {
  return arena.execute(std::forward<F>(f));
}

/// Callbacks that another library runs on its own TBB tasks (below): nothing outside TSan.
struct CallbackTokens {};
class CallbackFork {
 public:
  explicit CallbackFork(const CallbackTokens&) noexcept {}
};
class CallbackScope {
 public:
  explicit CallbackScope(const CallbackTokens&) noexcept {}
};

#else  // ThreadSanitizer

namespace detail {

struct Tokens {
  char fork = 0, join = 0, sort = 0;
};

inline void acquire(const char& token) noexcept { __tsan_acquire(const_cast<char*>(&token)); }
inline void release(const char& token) noexcept { __tsan_release(const_cast<char*>(&token)); }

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

/// The caller's side of one call: releases fork on construction, acquires join on every way out.
class ForkJoin {
 public:
  ForkJoin() noexcept {
    release(tokens_.fork);
    release(tokens_.sort);
  }
  ~ForkJoin() { join(); }
  /// Acquires join (and sort) now: before the caller reads what the tasks wrote into a result that
  /// is still inside the call (parallel_reduce's body, execute's return value).
  void join() const noexcept {
    acquire(tokens_.join);
    acquire(tokens_.sort);
  }
  ForkJoin(const ForkJoin&) = delete;
  ForkJoin& operator=(const ForkJoin&) = delete;
  [[nodiscard]] const Tokens* tokens() const noexcept { return &tokens_; }

 private:
  Tokens tokens_;
};

/// A task body's side: acquires fork on entry, releases join on every way out.
class TaskScope {
 public:
  explicit TaskScope(const Tokens& t) noexcept : t_(t) { acquire(t_.fork); }
  ~TaskScope() { release(t_.join); }
  TaskScope(const TaskScope&) = delete;
  TaskScope& operator=(const TaskScope&) = delete;

 private:
  const Tokens& t_;
};

/// parallel_for's body (a range or an index).
template <class Body>
class ForBody {
 public:
  ForBody(const Body& body, const Tokens* t) noexcept : body_(&body), tokens_(t) {}
  template <class Arg>
  void operator()(Arg&& arg) const {
    TaskScope scope(*tokens_);
    (*body_)(std::forward<Arg>(arg));
  }

 private:
  TaskPtr<const Body> body_;
  TaskPtr<const Tokens> tokens_;
};

/// parallel_reduce's functional form as an imperative body, as TBB's lambda_reduce_body does it:
/// its splitting constructor copies the identity on the thief's thread before any task body runs.
template <class Range, class Value, class RealBody, class Reduction>
class ReduceBody {
 public:
  ReduceBody(const Value& identity, const RealBody& body, const Reduction& reduction, const Tokens* t)
      : identity_(&identity), body_(&body), reduction_(&reduction), tokens_(t), value_(identity) {}
  ReduceBody(ReduceBody& left, tbb::split)
      : identity_(left.identity_),
        body_(left.body_),
        reduction_(left.reduction_),
        tokens_(left.tokens_),
        value_(identityAfterFork(*tokens_, *identity_)) {}
  ReduceBody(const ReduceBody&) = delete;
  ReduceBody& operator=(const ReduceBody&) = delete;

  void operator()(Range& range) {
    TaskScope scope(*tokens_);
    value_ = (*body_)(range, std::as_const(value_));
  }
  void join(ReduceBody& rhs) {
    acquire(tokens_->join);
    value_ = (*reduction_)(std::as_const(value_), std::as_const(rhs.value_));
    release(tokens_->join);
  }
  [[nodiscard]] Value take() { return std::move(value_); }

 private:
  static const Value& identityAfterFork(const Tokens& t, const Value& identity) noexcept {
    acquire(t.fork);
    return identity;
  }

  TaskPtr<const Value> identity_;
  TaskPtr<const RealBody> body_;
  TaskPtr<const Reduction> reduction_;
  TaskPtr<const Tokens> tokens_;
  Value value_;  // last: initialised after the fork token is acquired
};

/// parallel_sort's comparator: every comparison between the acquire and the release of one token.
template <class Compare>
class SortCompare {
 public:
  SortCompare(const Compare& comp, const Tokens* t) noexcept : comp_(&comp), tokens_(t) {}
  template <class A, class B>
  bool operator()(const A& a, const B& b) const {
    const Tokens& t = *tokens_;
    acquire(t.sort);
    const bool less = (*comp_)(a, b);
    release(t.sort);
    return less;
  }

 private:
  TaskPtr<const Compare> comp_;
  TaskPtr<const Tokens> tokens_;
};

/// execute()'s functor: task_arena::execute may hand it to a worker thread (when the arena has no
/// free slot for the caller), through the library.
template <class F>
class ArenaTask {
 public:
  ArenaTask(F& f, const Tokens* t) noexcept : f_(&f), tokens_(t) {}
  decltype(auto) operator()() const {
    TaskScope scope(*tokens_);
    return (*f_)();
  }

 private:
  TaskPtr<F> f_;
  TaskPtr<const Tokens> tokens_;
};

template <class T>
inline constexpr bool kIsIndex = std::is_integral_v<std::decay_t<T>>;

}  // namespace detail

/// tbb::parallel_for(range, body[, partitioner][, context]).
template <class Range, class Body, class... Rest, std::enable_if_t<!detail::kIsIndex<Range>, int> = 0>
void parallel_for(const Range& range, const Body& body, Rest&&... rest) {
  detail::ForkJoin fj;
  tbb::parallel_for(range, detail::ForBody<Body>(body, fj.tokens()), std::forward<Rest>(rest)...);
}

/// tbb::parallel_for(first, last, f[, partitioner][, context]).
template <class Index, class F, class... Rest,
          std::enable_if_t<detail::kIsIndex<Index> && !detail::kIsIndex<F>, int> = 0>
void parallel_for(Index first, Index last, const F& f, Rest&&... rest) {
  detail::ForkJoin fj;
  tbb::parallel_for(first, last, detail::ForBody<F>(f, fj.tokens()), std::forward<Rest>(rest)...);
}

/// tbb::parallel_for(first, last, step, f[, partitioner][, context]).
template <class Index, class F, class... Rest, std::enable_if_t<detail::kIsIndex<Index>, int> = 0>
void parallel_for(Index first, Index last, Index step, const F& f, Rest&&... rest) {
  detail::ForkJoin fj;
  tbb::parallel_for(first, last, step, detail::ForBody<F>(f, fj.tokens()), std::forward<Rest>(rest)...);
}

/// tbb::parallel_reduce(range, identity, real_body, reduction[, partitioner][, context]), the
/// functional form.
template <class Range, class Value, class RealBody, class Reduction, class... Rest>
Value parallel_reduce(const Range& range, const Value& identity, const RealBody& real_body,
                      const Reduction& reduction, Rest&&... rest) {
  detail::ForkJoin fj;
  detail::ReduceBody<Range, Value, RealBody, Reduction> body(identity, real_body, reduction, fj.tokens());
  tbb::parallel_reduce(range, body, std::forward<Rest>(rest)...);
  fj.join();  // before the result is read, not only at the scope's end
  return body.take();
}

/// tbb::parallel_sort(begin, end[, comp]). The same algorithm as oneTBB 2021's parallel_sort.h
/// (the same ranges, bodies and pretest, from tbb::detail::d1), run through the annotated
/// parallel_for so that the leaves' final element moves are ordered before the caller's reads.
template <class RandomIt, class Compare>
void parallel_sort(RandomIt begin, RandomIt end, const Compare& comp) {
  static_assert(TBB_VERSION_MAJOR == 2021, "parallel_sort's TSan path follows oneTBB 2021's parallel_sort.h");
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
    if (comp(*(k + 1), *k)) {
      sort();
      return;
    }
  }
  tbb::task_group_context context(tbb::detail::d0::PARALLEL_SORT);
  par::parallel_for(tbb::blocked_range<RandomIt>(k + 1, end), d1::quick_sort_pretest_body<RandomIt, Cmp>(cmp, context),
               tbb::auto_partitioner(), context);
  if (context.is_group_execution_cancelled()) sort();
}

template <class RandomIt>
void parallel_sort(RandomIt begin, RandomIt end) {
  par::parallel_sort(begin, end, std::less<typename std::iterator_traits<RandomIt>::value_type>());
}

/// arena.execute(f). The result is stored by the task and read by the caller after the join (the
/// task may run on a worker thread, and task_arena::execute reads its result before returning).
template <class Arena, class F>
decltype(auto) execute(Arena& arena, F&& f) {
  using Result = decltype(f());
  detail::ForkJoin fj;
  if constexpr (std::is_void_v<Result>) {
    arena.execute(detail::ArenaTask<std::remove_reference_t<F>>(f, fj.tokens()));
  } else if constexpr (std::is_reference_v<Result>) {
    std::remove_reference_t<Result>* result = nullptr;
    auto run = [&] { result = &f(); };
    arena.execute(detail::ArenaTask<decltype(run)>(run, fj.tokens()));
    fj.join();
    return static_cast<Result>(*result);
  } else {
    std::optional<Result> result;
    auto run = [&] { result.emplace(f()); };
    arena.execute(detail::ArenaTask<decltype(run)>(run, fj.tokens()));
    fj.join();
    return Result(std::move(*result));
  }
}

/// Callbacks that another library runs on its own TBB tasks, as Embree's BVH build calls a user
/// geometry's bounds function: that library's fork and join are as invisible to TSan as TBB's, and
/// no wrapper of this header sits on them. The tokens live in the callbacks' user data (taking
/// their address reads nothing); the caller holds a CallbackFork across the library call, and each
/// callback opens a CallbackScope first.
struct CallbackTokens {
  detail::Tokens tokens;
};

/// The caller's side: releases fork on construction, acquires join on destruction.
class CallbackFork {
 public:
  explicit CallbackFork(const CallbackTokens& t) noexcept : t_(t.tokens) {
    detail::release(t_.fork);
  }
  ~CallbackFork() { detail::acquire(t_.join); }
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

#endif  // VANTAGE_TSAN_TBB

}  // namespace vantage::par
