// Vantage's public API: include this one header to embed the engine.
#pragma once

#include "vantage/engine/build_info.hpp"
#include "vantage/engine/lidar.hpp"
#include "vantage/engine/mission.hpp"
#include "vantage/engine/occupancy_map.hpp"
#include "vantage/engine/parallel.hpp"
#include "vantage/engine/scene.hpp"
#include "vantage/engine/scorer.hpp"
#include "vantage/engine/terrain_occlusion.hpp"
#include "vantage/kernels/entropy.hpp"
#include "vantage/kernels/error.hpp"
#include "vantage/kernels/gain.hpp"
#include "vantage/kernels/geometry.hpp"
#include "vantage/kernels/ray_pattern.hpp"
#include "vantage/planners/costs.hpp"
#include "vantage/version.hpp"
