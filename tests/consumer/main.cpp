// Uses the installed package the way an embedder would: one header, the public API.
#include <vantage/vantage.hpp>

#include <cmath>
#include <cstdio>

int main() {
  const vantage::kernels::RayPattern pattern;  // SPEC §2 default: 110 x 360 rays
  const double h = vantage::kernels::entropy(0.5);
  if (pattern.size() != 39600 || std::abs(h - std::log(2.0)) > 1e-15) {
    std::fprintf(stderr, "consumer: unexpected result (rays %zu, H(0.5) %.17g)\n", pattern.size(), h);
    return 1;
  }
  std::printf("consumer OK: vantage %s, %zu rays\n", VANTAGE_VERSION_STRING, pattern.size());
  return 0;
}
