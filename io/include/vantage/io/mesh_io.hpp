// Triangle mesh files: OBJ, PLY, STL and Collada (.dae), each optionally bzip2-compressed (name.dae.bz2),
// read through assimp with their units and node transforms applied, Z up, in metres; binary PLY
// writing (what `vantage scene export` emits).
#pragma once

#include <cstddef>
#include <string>

#include "vantage/kernels/geometry.hpp"

namespace vantage::io {

/// File extensions readMesh() accepts (lower case, with the dot).
[[nodiscard]] const char* supportedMeshExtensions() noexcept;

/// Reads a triangle mesh. Collada files keep their own Z-up axis (assimp's up-axis conversion is
/// disabled) and their `<unit meter=…>` and node `<matrix>` transforms are applied, so a Gazebo model
/// loads in metres exactly as Gazebo shows it before the SDF's `<scale>` (which a scene file gives).
/// OBJ, PLY and STL carry no units and are read as metres. Polygons are triangulated; points and
/// lines are dropped; vertices with identical positions are merged; triangles are kept as
/// the file has them (degenerate ones too, so counts match other tools). A name ending in `.bz2` is
/// decompressed first and read as the format of the extension before it.
/// Throws vantage::FileError when the file cannot be opened, vantage::InputError (one line naming the
/// file) when it is empty, truncated, corrupt (bzip2 data too), of another format than its extension, has an unknown
/// extension, or holds no triangles or non-finite coordinates.
/// \note Threading guarantees: reentrant (each call owns its importer).
[[nodiscard]] TriangleMesh readMesh(const std::string& path);

/// As readMesh(), from bytes in memory; `extension` (".obj", ".dae", …) selects the format and
/// `name` is used in error messages. OBJ material libraries are not looked up.
[[nodiscard]] TriangleMesh readMeshFromMemory(const void* data, std::size_t size,
                                              const std::string& extension, const std::string& name);

/// Writes a binary little-endian PLY (float x, y, z vertices; uchar-counted int triangle lists) that
/// readMesh() reads back exactly. Throws vantage::FileError on failure.
void writeMeshPly(const std::string& path, const TriangleMesh& mesh);

}  // namespace vantage::io
