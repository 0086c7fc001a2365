// Mesh reading through assimp and binary PLY writing.
#include "vantage/io/mesh_io.hpp"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <unordered_map>
#include <vector>

#include "bzip2.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/kernels/error.hpp"

namespace vantage::io {
namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

bool supported(const std::string& ext) {
  return ext == ".obj" || ext == ".ply" || ext == ".stl" || ext == ".dae";
}

/// assimp's messages may span lines; errors from Vantage are one line.
std::string oneLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

/// Cheap content checks per format, so a file of another kind (or garbage) is not silently accepted
/// by one of assimp's lenient text parsers (its OBJ reader accepts almost any text).
void checkSignature(const std::string& ext, const unsigned char* data, std::size_t size,
                    const std::string& name) {
  if (size == 0) throw InputError("mesh file '" + name + "' is empty");
  const std::string head(reinterpret_cast<const char*>(data), std::min<std::size_t>(size, 512));
  auto bad = [&](const std::string& what) {
    throw InputError("mesh file '" + name + "' is not a " + what + " file");
  };
  if (ext == ".ply") {
    if (head.compare(0, 3, "ply") != 0) bad("PLY");
    // assimp's PLY reader does not return on a header without its terminator; check it here.
    const std::string text(reinterpret_cast<const char*>(data), std::min<std::size_t>(size, 1 << 16));
    if (text.find("\nend_header") == std::string::npos)
      throw InputError("mesh file '" + name + "' has a truncated or corrupt PLY header (no end_header)");
  } else if (ext == ".dae") {
    if (head.find('<') == std::string::npos ||
        (head.find("<?xml") == std::string::npos && head.find("COLLADA") == std::string::npos))
      bad("Collada (XML)");
  } else if (ext == ".stl") {
    const bool ascii = head.compare(0, 5, "solid") == 0 && head.find("facet") != std::string::npos;
    if (!ascii) {
      // Binary STL: 80-byte header, uint32 count, 50 bytes a facet; the size must match exactly.
      if (size < 84) bad("STL");
      std::uint32_t n = 0;
      std::memcpy(&n, data + 80, 4);
      if (84 + 50ull * n != size)
        throw InputError("mesh file '" + name + "' is not a valid binary STL file (" + std::to_string(size) +
                         " bytes for " + std::to_string(n) + " facets: truncated or corrupt)");
    }
  } else if (ext == ".obj") {
    // An OBJ is text with at least one vertex and one face line.
    const std::size_t probe = std::min<std::size_t>(size, 4096);
    for (std::size_t i = 0; i < probe; ++i) {
      const unsigned char c = data[i];
      if (c == 0 || (c < 0x09) || (c > 0x0d && c < 0x20)) bad("Wavefront OBJ (text)");
    }
  }
}

struct PositionHash {
  std::size_t operator()(const Eigen::Vector3f& v) const noexcept {
    std::uint32_t b[3];
    std::memcpy(b, v.data(), sizeof b);
    std::uint64_t h = 1469598103934665603ull;
    for (std::uint32_t x : b) h = (h ^ x) * 1099511628211ull;
    return static_cast<std::size_t>(h);
  }
};

void collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, TriangleMesh& out,
             std::unordered_map<Eigen::Vector3f, int, PositionHash>& index, const std::string& name) {
  const aiMatrix4x4 m = parent * node->mTransformation;
  for (unsigned int k = 0; k < node->mNumMeshes; ++k) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[k]];
    std::vector<int> remap(mesh->mNumVertices);
    for (unsigned int v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = m * mesh->mVertices[v];
      const Eigen::Vector3f q(p.x, p.y, p.z);
      if (!q.allFinite()) throw InputError("mesh file '" + name + "' has non-finite vertex coordinates");
      auto [it, inserted] = index.emplace(q + Eigen::Vector3f::Zero(), static_cast<int>(out.vertices.size()));
      if (inserted) out.vertices.push_back(q);
      remap[v] = it->second;
    }
    for (unsigned int f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      Eigen::Vector3i t;
      for (int c = 0; c < 3; ++c) {
        const unsigned int i = face.mIndices[c];
        if (i >= mesh->mNumVertices)
          throw InputError("mesh file '" + name + "' has a face index out of range");
        t[c] = remap[i];
      }
      out.triangles.push_back(t);
    }
  }
  for (unsigned int c = 0; c < node->mNumChildren; ++c)
    collect(scene, node->mChildren[c], m, out, index, name);
}

TriangleMesh importMesh(const unsigned char* data, std::size_t size, const std::string& ext,
                        const std::string& name) {
  if (!supported(ext))
    throw InputError("mesh file '" + name + "' has an unsupported extension '" + ext + "' (expected " +
                     supportedMeshExtensions() + ")");
  checkSignature(ext, data, size, name);
  Assimp::Importer importer;
  // Keep Collada's own Z-up instead of assimp's conversion to Y-up; units and node matrices stay.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const unsigned int flags = aiProcess_Triangulate | aiProcess_ValidateDataStructure | aiProcess_SortByPType;
  const aiScene* scene = importer.ReadFileFromMemory(data, size, flags, ext.c_str() + 1);
  if (scene == nullptr && std::string(importer.GetErrorString()).find("mNumMeshes is 0") != std::string::npos)
    throw InputError("mesh file '" + name + "' holds no triangles");
  if (scene == nullptr)
    throw InputError("cannot read mesh file '" + name + "': " + oneLine(importer.GetErrorString()));
  if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0 || scene->mRootNode == nullptr)
    throw InputError("mesh file '" + name + "' is incomplete (truncated or corrupt)");
  TriangleMesh out;
  std::unordered_map<Eigen::Vector3f, int, PositionHash> index;
  collect(scene, scene->mRootNode, aiMatrix4x4(), out, index, name);
  if (out.triangles.empty()) throw InputError("mesh file '" + name + "' holds no triangles");
  return out;
}

}  // namespace

const char* supportedMeshExtensions() noexcept {
  return ".obj .ply .stl .dae, each optionally bzip2-compressed as .bz2";
}

TriangleMesh readMesh(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw FileError("cannot open mesh file '" + path + "'");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError("cannot open mesh file '" + path + "'");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw FileError("cannot read mesh file '" + path + "'");
  std::string ext = lowerExtension(path);
  if (ext == ".bz2") {  // name.dae.bz2: the format is the extension before .bz2
    if (!detail::isBzip2(bytes)) throw InputError("mesh file '" + path + "' is not bzip2 data");
    bytes = detail::bunzip(bytes, "mesh file '" + path + "'");
    ext = lowerExtension(std::filesystem::path(path).stem().string());
  }
  return importMesh(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), ext, path);
}

TriangleMesh readMeshFromMemory(const void* data, std::size_t size, const std::string& extension,
                                const std::string& name) {
  std::string ext = extension;
  if (!ext.empty() && ext[0] != '.') ext = "." + ext;
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return importMesh(static_cast<const unsigned char*>(data), size, ext, name);
}

void writeMeshPly(const std::string& path, const TriangleMesh& mesh) {
  AtomicFile file(path);
  std::ofstream& out = file.stream();
  out << "ply\nformat binary_little_endian 1.0\ncomment written by vantage (metres, Z up)\n"
      << "element vertex " << mesh.vertices.size()
      << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "element face " << mesh.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  static_assert(sizeof(float) == 4 && sizeof(int) == 4, "PLY float/int are 32-bit");
  // PLY binary_little_endian: this writer assumes a little-endian host (x86-64, AArch64).
  for (const auto& v : mesh.vertices) out.write(reinterpret_cast<const char*>(v.data()), 12);
  for (const auto& t : mesh.triangles) {
    const unsigned char n = 3;
    out.write(reinterpret_cast<const char*>(&n), 1);
    out.write(reinterpret_cast<const char*>(t.data()), 12);
  }
  file.commit();
}

}  // namespace vantage::io
