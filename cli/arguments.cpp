#include "arguments.hpp"

#include <cmath>
#include <sstream>

#include "vantage/kernels/error.hpp"

namespace vantage::cli {

Pose2 parsePose(const std::string& text) {
  std::stringstream in(text);
  Pose2 p;
  char c1 = 0, c2 = 0;
  if (!(in >> p.x >> c1 >> p.y >> c2 >> p.yaw) || c1 != ',' || c2 != ',' || !(in >> std::ws).eof() ||
      !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.yaw))
    throw InputError("--pose must be three finite numbers 'x,y,yaw' (yaw in radians), got '" + text + "'");
  return p;
}

}  // namespace vantage::cli
