// libFuzzer target for io::readSceneFile. A mesh file `mesh.obj` sits beside the input, so that a
// scene naming it gets past the existence check and on to the placement keys.
#include <cmath>
#include <cstdint>

#include "fuzz_input.hpp"
#include "vantage/io/scene_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool mesh_written = [] {
    const std::uint8_t obj[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    vantage::fuzz::writeInput(obj, sizeof obj - 1, "mesh.obj");
    return true;
  }();
  (void)mesh_written;
  const std::string path = vantage::fuzz::writeInput(data, size, "scene.yaml");
  vantage::fuzz::loadExpectingCleanErrors([&] {
    const auto scene = vantage::io::readSceneFile(path);
    // promised: finite numbers, positive scales, a non-negative margin
    if (!std::isfinite(scene.start.x) || !std::isfinite(scene.start.y) || !std::isfinite(scene.start.yaw) ||
        !(scene.roi_margin >= 0.0) || !scene.object.scale.allFinite() ||
        (scene.object.scale.array() <= 0.0).any())
      __builtin_trap();
  });
  return 0;
}
