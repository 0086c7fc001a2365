// Point cloud files: PCD (ASCII, binary and binary_compressed), PLY (ASCII and binary little-endian), and plain
// "x y z" text, each optionally bzip2-compressed (.bz2); PLY writing.
#pragma once

#include <string>

#include "vantage/kernels/geometry.hpp"

namespace vantage::io {

/// Reads a cloud, format by content/extension. Points at the origin (zero range) and non-finite
/// points are dropped. Throws vantage::FileError when unreadable, vantage::InputError when corrupt,
/// truncated, empty or of an unknown format.
[[nodiscard]] PointCloud readPointCloud(const std::string& path);

/// Writes a binary little-endian PLY with float x, y, z. Throws vantage::FileError on failure.
void writePly(const std::string& path, const PointCloud& points);

}  // namespace vantage::io
