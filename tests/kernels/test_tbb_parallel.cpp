// vantage::par: TBB's parallel algorithms as every call site uses them. In a normal build they are
// TBB's own; under ThreadSanitizer they add the fork and join annotations (tbb_parallel.hpp), and
// these tests are the smallest cases that TSan would report without them.
#include <catch2/catch.hpp>
#include <tbb/blocked_range.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "vantage/kernels/tbb_parallel.hpp"

namespace par = vantage::par;

namespace {

std::vector<std::uint64_t> randomValues(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::uint64_t> v(n);
  for (auto& x : v) x = rng() % 100000;  // with repeats
  return v;
}

}  // namespace

TEST_CASE("par::parallel_for: every form visits each index once, data flows in and out", "[determinism]") {
  const auto in = randomValues(50000, 1);
  tbb::task_arena arena(3);
  par::execute(arena, [&] {
    std::vector<std::uint64_t> out(in.size(), 0);
    par::parallel_for(tbb::blocked_range<std::size_t>(0, in.size(), 256), [&](const auto& r) {
      for (std::size_t i = r.begin(); i < r.end(); ++i) out[i] = 2 * in[i];
    });
    for (std::size_t i = 0; i < in.size(); ++i) REQUIRE(out[i] == 2 * in[i]);

    std::vector<std::uint64_t> again(in.size(), 0);
    par::parallel_for(
        tbb::blocked_range<std::size_t>(0, in.size(), 1000),
        [&](const auto& r) {
          for (std::size_t i = r.begin(); i < r.end(); ++i) again[i] = out[i] + 1;
        },
        tbb::simple_partitioner());
    std::vector<std::uint64_t> by_index(in.size(), 0);
    par::parallel_for(std::size_t{0}, in.size(), [&](std::size_t i) { by_index[i] = again[i] + 1; });
    std::vector<std::uint64_t> strided(in.size(), 0);
    par::parallel_for(std::size_t{0}, in.size(), std::size_t{2}, [&](std::size_t i) { strided[i] = 7; });
    for (std::size_t i = 0; i < in.size(); ++i) {
      REQUIRE(by_index[i] == 2 * in[i] + 2);
      REQUIRE(strided[i] == (i % 2 == 0 ? 7u : 0u));
    }
  });
}

TEST_CASE("par::parallel_for: nested loops and an exception thrown by a task", "[determinism]") {
  std::vector<std::vector<int>> grid(16, std::vector<int>(4096, 0));
  par::parallel_for(std::size_t{0}, grid.size(), [&](std::size_t row) {
    par::parallel_for(tbb::blocked_range<std::size_t>(0, grid[row].size(), 64), [&](const auto& r) {
      for (std::size_t i = r.begin(); i < r.end(); ++i) grid[row][i] = static_cast<int>(row * i % 97);
    });
  });
  for (std::size_t row = 0; row < grid.size(); ++row)
    for (std::size_t i = 0; i < grid[row].size(); ++i) REQUIRE(grid[row][i] == static_cast<int>(row * i % 97));

  std::vector<int> seen(100000, 0);
  CHECK_THROWS_AS(par::parallel_for(tbb::blocked_range<std::size_t>(0, seen.size(), 100),
                                    [&](const auto& r) {
                                      for (std::size_t i = r.begin(); i < r.end(); ++i) {
                                        seen[i] = 1;
                                        if (i == 54321) throw std::runtime_error("task " + std::to_string(i));
                                      }
                                    }),
                  std::runtime_error);
  CHECK(seen[54321] == 1);
}

TEST_CASE("par: the exception of the lowest throwing index, for any thread count", "[determinism]") {
  // Every positive multiple of 997 throws, from many tasks at once: the one rethrown is always the
  // lowest, 997, however the tasks were split and scheduled.
  const auto throws = [](std::size_t i) { return i > 0 && i % 997 == 0; };
  for (int threads : {1, 2, 4}) {
    tbb::task_arena arena(threads);
    for (int round = 0; round < 20; ++round) {
      std::string what;
      try {
        par::execute(arena, [&] {
          par::parallel_for(tbb::blocked_range<std::size_t>(0, 200000, 50), [&](const auto& r) {
            for (std::size_t i = r.begin(); i < r.end(); ++i)
              if (throws(i)) throw std::runtime_error(std::to_string(i));
          });
        });
      } catch (const std::runtime_error& e) {
        what = e.what();
      }
      CHECK(what == "997");

      std::string by_index;
      try {
        par::execute(arena, [&] {
          par::parallel_for(std::size_t{0}, std::size_t{50000}, [&](std::size_t i) {
            if (throws(i)) throw std::out_of_range(std::to_string(i));
          });
        });
      } catch (const std::out_of_range& e) {
        by_index = e.what();
      }
      CHECK(by_index == "997");

      std::string reduced;
      try {
        (void)par::execute(arena, [&] {
          return par::parallel_reduce(
              tbb::blocked_range<std::size_t>(0, 200000, 64), std::size_t{0},
              [&](const tbb::blocked_range<std::size_t>& r, std::size_t acc) {
                for (std::size_t i = r.begin(); i < r.end(); ++i) {
                  if (throws(i)) throw std::runtime_error("reduce " + std::to_string(i));
                  acc += i;
                }
                return acc;
              },
              std::plus<>());
        });
      } catch (const std::runtime_error& e) {
        reduced = e.what();
      }
      CHECK(reduced == "reduce 997");
    }
  }
}

TEST_CASE("par::execute: the functor's exception reaches the caller, also from a busy arena", "[determinism]") {
  tbb::task_arena arena(2);
  std::vector<std::string> seen(4);
  std::vector<std::thread> callers;
  for (std::size_t k = 0; k < seen.size(); ++k)
    callers.emplace_back([&arena, &out = seen[k], k] {
      try {
        par::execute(arena, [&]() -> int { throw std::runtime_error("caller " + std::to_string(k)); });
      } catch (const std::runtime_error& e) {
        out = e.what();
      }
    });
  for (auto& t : callers) t.join();
  for (std::size_t k = 0; k < seen.size(); ++k) CHECK(seen[k] == "caller " + std::to_string(k));
}

TEST_CASE("par::parallel_reduce: the functional form reduces to the serial result", "[determinism]") {
  const auto in = randomValues(200000, 2);
  const std::uint64_t serial = std::accumulate(in.begin(), in.end(), std::uint64_t{0});
  for (int threads : {1, 2, 4}) {
    tbb::task_arena arena(threads);
    const std::uint64_t sum = par::execute(arena, [&] {
      return par::parallel_reduce(
          tbb::blocked_range<std::size_t>(0, in.size(), 512), std::uint64_t{0},
          [&](const tbb::blocked_range<std::size_t>& r, std::uint64_t acc) {
            for (std::size_t i = r.begin(); i < r.end(); ++i) acc += in[i];
            return acc;
          },
          std::plus<>());
    });
    CHECK(sum == serial);
    // A value type with heap storage, as the voxel walks use: concatenate the blocks, then sort.
    std::vector<std::uint64_t> all = par::execute(arena, [&] {
      return par::parallel_reduce(
          tbb::blocked_range<std::size_t>(0, in.size(), 512), std::vector<std::uint64_t>{},
          [&](const tbb::blocked_range<std::size_t>& r, std::vector<std::uint64_t> acc) {
            acc.insert(acc.end(), in.begin() + static_cast<std::ptrdiff_t>(r.begin()),
                       in.begin() + static_cast<std::ptrdiff_t>(r.end()));
            return acc;
          },
          [](std::vector<std::uint64_t> a, const std::vector<std::uint64_t>& b) {
            a.insert(a.end(), b.begin(), b.end());
            return a;
          });
    });
    std::sort(all.begin(), all.end());
    auto sorted = in;
    std::sort(sorted.begin(), sorted.end());
    CHECK(all == sorted);
  }
}

TEST_CASE("par::parallel_sort: the serial sort's order, from shuffled, sorted and reversed input",
          "[determinism]") {
  for (std::size_t n : {std::size_t{100}, std::size_t{100000}}) {
    const auto in = randomValues(n, 3);
    auto expected = in;
    std::sort(expected.begin(), expected.end());
    tbb::task_arena arena(3);
    par::execute(arena, [&] {
      auto a = in;
      par::parallel_sort(a.begin(), a.end());
      CHECK(a == expected);
      par::parallel_sort(a.begin(), a.end());  // already sorted: the pretest path
      CHECK(a == expected);
      std::reverse(a.begin(), a.end());
      par::parallel_sort(a.begin(), a.end(), [](std::uint64_t x, std::uint64_t y) { return x > y; });
      CHECK(std::equal(a.begin(), a.end(), expected.rbegin()));
      par::parallel_sort(a.begin(), a.end(), std::less<>());
      CHECK(a == expected);
      // Sorted at the front, not further on: the pretest meets the unsorted pair in a later chunk.
      if (a.size() > 1000) {
        std::swap(a[a.size() - 300], a[a.size() - 2]);
        par::parallel_sort(a.begin(), a.end());
        CHECK(a == expected);
      }
    });
  }
}

TEST_CASE("par::execute: an arena shared by several callers returns each caller's result", "[determinism]") {
  // More callers than the arena has slots: some calls are handed to the arena's worker.
  tbb::task_arena arena(2);
  std::vector<std::vector<int>> results(4);
  std::vector<std::thread> callers;
  for (std::size_t k = 0; k < results.size(); ++k)
    callers.emplace_back([&arena, &out = results[k], k] {
      out = par::execute(arena, [&] {
        std::vector<int> v(1000);
        par::parallel_for(std::size_t{0}, v.size(), [&](std::size_t i) { v[i] = static_cast<int>(i + k); });
        return v;
      });
    });
  for (auto& t : callers) t.join();
  for (std::size_t k = 0; k < results.size(); ++k) {
    REQUIRE(results[k].size() == 1000);
    for (std::size_t i = 0; i < 1000; ++i) REQUIRE(results[k][i] == static_cast<int>(i + k));
  }
}
