// Entropy (Eq. 3) and the closed-form run integral (SPEC §2, Exactness) against direct sums.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "vantage/kernels/entropy.hpp"

using vantage::kernels::entropy;
using vantage::kernels::integrateRun;

TEST_CASE("entropy matches its definition and limits", "[unit]") {
  CHECK(entropy(0.5) == Approx(std::log(2.0)).epsilon(1e-15));
  CHECK(entropy(0.0) == 0.0);
  CHECK(entropy(1.0) == 0.0);
  CHECK(entropy(0.1192) == Approx(-0.1192 * std::log(0.1192) - 0.8808 * std::log(0.8808)).epsilon(1e-14));
  CHECK(entropy(0.3) == Approx(entropy(0.7)).epsilon(1e-15));  // symmetric
  CHECK(entropy(1e-300) >= 0.0);
}

TEST_CASE("closed-form run equals the voxel-by-voxel sum", "[property]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> prob(0.0, 1.0);
  std::uniform_int_distribution<int> len(0, 400);
  for (int trial = 0; trial < 2000; ++trial) {
    const double p = (trial % 10 == 0) ? 0.0 : prob(rng);
    const double v0 = prob(rng);
    const int k = len(rng);
    const double h = entropy(p);
    double v = v0, g = 0.0;
    for (int i = 0; i < k; ++i) {
      g += v * h;
      v *= 1.0 - p;
    }
    const auto run = integrateRun(v0, p, h, k);
    CHECK(run.gain == Approx(g).epsilon(1e-12).margin(1e-300));
    CHECK(run.visibility == Approx(v).epsilon(1e-12).margin(1e-300));
  }
}

TEST_CASE("all-unknown run gives 2 ln2 (1 - 2^-n)", "[unit]") {
  for (int n : {1, 2, 5, 17, 60}) {
    const auto run = integrateRun(1.0, 0.5, entropy(0.5), n);
    CHECK(run.gain == Approx(2.0 * std::log(2.0) * (1.0 - std::pow(2.0, -n))).epsilon(1e-14));
    CHECK(run.visibility == Approx(std::pow(2.0, -n)).epsilon(1e-14));
  }
  const auto none = integrateRun(0.25, 0.5, entropy(0.5), 0);
  CHECK(none.gain == 0.0);
  CHECK(none.visibility == 0.25);
}
