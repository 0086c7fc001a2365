// ThreadArena limits concurrency and runs the work it is given.
#include <catch2/catch.hpp>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>

#include "vantage/engine/parallel.hpp"
#include "vantage/kernels/error.hpp"

TEST_CASE("ThreadArena caps TBB concurrency", "[unit]") {
  for (int n : {1, 2, 3}) {
    vantage::ThreadArena arena(n);
    CHECK(arena.threads() == n);
    int seen = 0;
    std::atomic<long> sum{0};
    arena.execute([&] {
      seen = tbb::this_task_arena::max_concurrency();
      tbb::parallel_for(0, 1000, [&](int i) { sum += i; });
    });
    CHECK(seen == n);
    CHECK(sum == 999 * 1000 / 2);
  }
  CHECK(vantage::ThreadArena(0).threads() >= 1);
  CHECK_THROWS_AS(vantage::ThreadArena(5000), vantage::InputError);
}
