// Point cloud readers (PCD v0.7 ascii, binary and binary_compressed, PLY, plain "x y z" text; optionally
// bzip2) and a binary PLY writer.
#include "vantage/io/point_cloud_io.hpp"

#include <bzlib.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>
#include <vector>

#include "bzip2.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/kernels/error.hpp"

namespace vantage::io {
namespace {

[[noreturn]] void corrupt(const std::string& path, const std::string& why) {
  throw InputError("point cloud '" + path + "': " + why);
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError("cannot open point cloud file '" + path + "'");
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw FileError("cannot read point cloud file '" + path + "'");
  return data;
}

bool startsWith(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

/// Splits off the next line (without '\n' or a trailing '\r'); pos moves past it.
std::string_view nextLine(std::string_view data, std::size_t& pos) {
  const std::size_t end = data.find('\n', pos);
  std::string_view line =
      data.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
  pos = end == std::string_view::npos ? data.size() : end + 1;
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

std::vector<std::string_view> tokens(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t b = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > b) out.push_back(line.substr(b, i - b));
  }
  return out;
}

bool parseDouble(std::string_view t, double& v) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

bool parseCount(std::string_view t, std::size_t& v) {
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

void keep(PointCloud& cloud, double x, double y, double z) {
  const Eigen::Vector3f p(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  if (!p.allFinite()) return;                                   // NaN marks "no return" in PCD/PLY exports
  if (p.x() == 0.0f && p.y() == 0.0f && p.z() == 0.0f) return;  // zero range: no return
  cloud.push_back(p);
}

/// A scalar type of PCD (SIZE + TYPE) or PLY (type name).
struct Scalar {
  char kind = 'F';  // F float, I signed, U unsigned
  int size = 4;
};

double readScalar(const char* p, Scalar s) {
  switch (s.kind) {
    case 'F':
      if (s.size == 4) {
        float f;
        std::memcpy(&f, p, 4);
        return f;
      } else {
        double d;
        std::memcpy(&d, p, 8);
        return d;
      }
    case 'I': {
      if (s.size == 1) return static_cast<std::int8_t>(*p);
      if (s.size == 2) {
        std::int16_t v;
        std::memcpy(&v, p, 2);
        return v;
      }
      if (s.size == 4) {
        std::int32_t v;
        std::memcpy(&v, p, 4);
        return v;
      }
      std::int64_t v;
      std::memcpy(&v, p, 8);
      return static_cast<double>(v);
    }
    default: {
      if (s.size == 1) return static_cast<std::uint8_t>(*p);
      if (s.size == 2) {
        std::uint16_t v;
        std::memcpy(&v, p, 2);
        return v;
      }
      if (s.size == 4) {
        std::uint32_t v;
        std::memcpy(&v, p, 4);
        return v;
      }
      std::uint64_t v;
      std::memcpy(&v, p, 8);
      return static_cast<double>(v);
    }
  }
}

bool littleEndianHost() {
  const std::uint16_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

/// LZF decompression (liblzf's lzf_d.c, the codec of PCL's binary_compressed PCD): a control byte
/// below 32 starts a run of ctrl + 1 literal bytes; otherwise its top three bits (7: plus the next
/// byte) give the length - 2 of a copy from earlier output, at an offset from its low five bits and
/// the following byte. Returns false unless `in` decodes to exactly out.size() bytes.
bool lzfDecompress(std::string_view in, std::vector<char>& out) {
  std::size_t ip = 0, op = 0;
  while (ip < in.size()) {
    const unsigned ctrl = static_cast<unsigned char>(in[ip++]);
    if (ctrl < 32) {
      const std::size_t run = ctrl + 1;
      if (run > in.size() - ip || run > out.size() - op) return false;
      std::memcpy(out.data() + op, in.data() + ip, run);
      ip += run;
      op += run;
    } else {
      std::size_t len = ctrl >> 5;
      if (ip >= in.size()) return false;
      if (len == 7) {
        len += static_cast<unsigned char>(in[ip++]);
        if (ip >= in.size()) return false;
      }
      const std::size_t back =
          ((static_cast<std::size_t>(ctrl & 31u) << 8) | static_cast<unsigned char>(in[ip++])) + 1;
      len += 2;
      if (back > op || len > out.size() - op) return false;
      for (std::size_t k = 0; k < len; ++k, ++op) out[op] = out[op - back];  // may overlap: byte by byte
    }
  }
  return op == out.size();
}

// ---- PCD v0.7 (pointclouds.org/documentation/tutorials/pcd_file_format) ---------------------
PointCloud readPcd(const std::string& path, std::string_view data) {
  std::vector<std::string> fields;
  std::vector<Scalar> scalars;
  std::vector<std::size_t> counts;
  std::size_t n_sizes = 0, n_types = 0;
  std::size_t width = 0, height = 1, points = 0;
  bool have_points = false;
  std::string mode;
  std::size_t pos = 0;
  while (pos < data.size()) {
    const std::string_view line = nextLine(data, pos);
    const auto t = tokens(line);
    if (t.empty() || t[0].front() == '#') continue;
    const std::string_view key = t[0];
    auto countArg = [&](std::size_t i) {
      std::size_t v = 0;
      if (t.size() <= i || !parseCount(t[i], v))
        corrupt(path, "bad PCD header line '" + std::string(line) + "'");
      return v;
    };
    if (key == "VERSION") continue;
    if (key == "FIELDS") {
      for (std::size_t i = 1; i < t.size(); ++i) fields.emplace_back(t[i]);
    } else if (key == "SIZE") {
      for (std::size_t i = 1; i < t.size(); ++i) {
        scalars.resize(std::max(scalars.size(), i));
        const std::size_t bytes = countArg(i);
        scalars[i - 1].size = bytes <= 8 ? static_cast<int>(bytes) : 0;  // 0: rejected below
      }
      n_sizes = t.size() - 1;
    } else if (key == "TYPE") {
      for (std::size_t i = 1; i < t.size(); ++i) {
        scalars.resize(std::max(scalars.size(), i));
        scalars[i - 1].kind = t[i].size() == 1 ? t[i][0] : '?';
      }
      n_types = t.size() - 1;
    } else if (key == "COUNT") {
      for (std::size_t i = 1; i < t.size(); ++i) counts.push_back(countArg(i));
    } else if (key == "WIDTH") {
      width = countArg(1);
    } else if (key == "HEIGHT") {
      height = countArg(1);
    } else if (key == "POINTS") {
      points = countArg(1);
      have_points = true;
    } else if (key == "VIEWPOINT") {
      continue;  // sensor pose; Vantage's clouds are already in the map frame
    } else if (key == "DATA") {
      if (t.size() < 2) corrupt(path, "PCD DATA line names no encoding");
      mode = std::string(t[1]);
      break;
    } else {
      corrupt(path, "unknown PCD header keyword '" + std::string(key) + "'");
    }
  }
  if (mode.empty()) corrupt(path, "PCD header has no DATA line (truncated?)");
  if (fields.empty()) corrupt(path, "PCD header has no FIELDS");
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (n_sizes != fields.size() || n_types != fields.size() || counts.size() != fields.size())
    corrupt(path, "PCD FIELDS, SIZE, TYPE and COUNT have different lengths");
  for (const auto& s : scalars) {
    const bool ok =
        (s.kind == 'F' && (s.size == 4 || s.size == 8)) ||
        ((s.kind == 'I' || s.kind == 'U') && (s.size == 1 || s.size == 2 || s.size == 4 || s.size == 8));
    if (!ok) corrupt(path, "unsupported PCD TYPE/SIZE combination");
  }
  std::size_t grid = 0;
  if (__builtin_mul_overflow(width, height, &grid)) corrupt(path, "PCD WIDTH x HEIGHT overflows");
  if (!have_points) points = grid;
  if (points != grid) corrupt(path, "PCD POINTS does not equal WIDTH x HEIGHT");
  if (points == 0) corrupt(path, "PCD file holds no points");

  // byte offset and value index of x, y, z
  std::size_t stride = 0, values = 0;
  std::size_t off[3] = {0, 0, 0}, idx[3] = {0, 0, 0}, field_size[3] = {0, 0, 0};
  Scalar type[3];
  bool found[3] = {false, false, false};
  for (std::size_t f = 0; f < fields.size(); ++f) {
    for (int a = 0; a < 3; ++a) {
      if (fields[f] == std::string(1, static_cast<char>('x' + a))) {
        off[a] = stride;
        idx[a] = values;
        field_size[a] = static_cast<std::size_t>(scalars[f].size) * counts[f];
        type[a] = scalars[f];
        found[a] = true;
      }
    }
    // A COUNT near 2^64 would wrap the record's size and put x, y, z outside it.
    std::size_t field_bytes = 0;
    if (counts[f] == 0 ||
        __builtin_mul_overflow(static_cast<std::size_t>(scalars[f].size), counts[f], &field_bytes) ||
        __builtin_add_overflow(stride, field_bytes, &stride) ||
        __builtin_add_overflow(values, counts[f], &values))
      corrupt(path, "PCD SIZE x COUNT of the fields overflow at field '" + fields[f] + "' (COUNT " +
                        std::to_string(counts[f]) + ")");
  }
  if (!found[0] || !found[1] || !found[2]) corrupt(path, "PCD FIELDS lack x, y or z");

  // Never trust the header's count for memory: a record takes at least `stride` bytes in binary and two
  // characters per value in ASCII, so the file's own size bounds what is reserved (and a header claiming
  // more points than the file can hold is truncated, not a reason to allocate).
  const std::size_t remaining = data.size() - pos;
  const std::size_t min_record =
      mode == "binary" ? std::max<std::size_t>(stride, 1) : std::max<std::size_t>(2 * values, 2);
  PointCloud cloud;
  cloud.reserve(std::min(points, remaining / min_record));
  if (mode == "binary") {
    if (!littleEndianHost()) corrupt(path, "binary PCD on a big-endian host is not supported");
    if (stride == 0 || points > remaining / stride)
      corrupt(path, "truncated binary PCD data (" + std::to_string(remaining) + " bytes for " +
                        std::to_string(points) + " points of " + std::to_string(stride) + " bytes)");
    if (data.size() - pos < points * stride)
      corrupt(path, "truncated binary PCD data (" + std::to_string(data.size() - pos) + " of " +
                        std::to_string(points * stride) + " bytes)");
    const char* base = data.data() + pos;
    for (std::size_t i = 0; i < points; ++i) {
      const char* rec = base + i * stride;
      keep(cloud, readScalar(rec + off[0], type[0]), readScalar(rec + off[1], type[1]),
           readScalar(rec + off[2], type[2]));
    }
  } else if (mode == "ascii") {
    std::size_t read = 0;
    while (pos < data.size() && read < points) {
      const std::string_view line = nextLine(data, pos);
      const auto t = tokens(line);
      if (t.empty()) continue;
      if (t.size() != values)
        corrupt(path, "PCD point " + std::to_string(read) + " has " + std::to_string(t.size()) +
                          " values, expected " + std::to_string(values));
      double v[3];
      for (int a = 0; a < 3; ++a) {
        std::string_view tok = t[idx[a]];
        if (tok == "nan" || tok == "NaN" || tok == "-nan") {
          v[a] = std::nan("");
          continue;
        }
        if (!parseDouble(tok, v[a]))
          corrupt(path, "PCD point " + std::to_string(read) + " has a non-numeric value");
      }
      keep(cloud, v[0], v[1], v[2]);
      ++read;
    }
    if (read < points)
      corrupt(path, "truncated ASCII PCD data (" + std::to_string(read) + " of " + std::to_string(points) +
                        " points)");
  } else if (mode == "binary_compressed") {
    // PCL's layout: compressed and uncompressed sizes (uint32 each), then LZF data that unpacks to the
    // fields one after another, each for all points (x x x ... y y y ...).
    if (!littleEndianHost()) corrupt(path, "binary_compressed PCD on a big-endian host is not supported");
    std::uint32_t packed_size = 0, unpacked_size = 0;
    if (remaining < 8) corrupt(path, "truncated binary_compressed PCD data (no sizes)");
    std::memcpy(&packed_size, data.data() + pos, 4);
    std::memcpy(&unpacked_size, data.data() + pos + 4, 4);
    if (packed_size > remaining - 8)
      corrupt(path, "truncated binary_compressed PCD data (" + std::to_string(remaining - 8) + " of " +
                        std::to_string(packed_size) + " compressed bytes)");
    if (stride == 0 || points > unpacked_size / stride || points * stride != unpacked_size)
      corrupt(path, "binary_compressed PCD unpacks to " + std::to_string(unpacked_size) + " bytes, " +
                        std::to_string(points) + " points of " + std::to_string(stride) + " bytes need " +
                        (stride != 0 && points <= std::numeric_limits<std::size_t>::max() / stride
                             ? std::to_string(points * stride)
                             : std::string("more")));
    // One LZF step (3 bytes) yields at most 264 bytes: a larger claim is corrupt, whatever it says.
    if (unpacked_size / 88 > packed_size)
      corrupt(path, "binary_compressed PCD claims " + std::to_string(unpacked_size) + " bytes from " +
                        std::to_string(packed_size) + " compressed, more than LZF can produce");
    std::vector<char> unpacked(unpacked_size);
    if (!lzfDecompress(data.substr(pos + 8, packed_size), unpacked))
      corrupt(path, "corrupt binary_compressed PCD data (LZF)");
    for (std::size_t i = 0; i < points; ++i) {
      double v[3];
      for (int a = 0; a < 3; ++a)
        v[a] = readScalar(unpacked.data() + points * off[a] + i * field_size[a], type[a]);
      keep(cloud, v[0], v[1], v[2]);
    }
  } else {
    corrupt(path, "PCD DATA '" + mode + "' is not supported (ascii, binary or binary_compressed)");
  }
  if (cloud.empty()) corrupt(path, "holds no valid points");
  return cloud;
}

// ---- PLY (paulbourke.net/dataformats/ply) --------------------------------------------------
bool plyType(std::string_view name, Scalar& s) {
  static const std::pair<std::string_view, Scalar> table[] = {
      {"char", {'I', 1}},  {"int8", {'I', 1}},    {"uchar", {'U', 1}},  {"uint8", {'U', 1}},
      {"short", {'I', 2}}, {"int16", {'I', 2}},   {"ushort", {'U', 2}}, {"uint16", {'U', 2}},
      {"int", {'I', 4}},   {"int32", {'I', 4}},   {"uint", {'U', 4}},   {"uint32", {'U', 4}},
      {"float", {'F', 4}}, {"float32", {'F', 4}}, {"double", {'F', 8}}, {"float64", {'F', 8}}};
  for (const auto& [n, t] : table)
    if (n == name) {
      s = t;
      return true;
    }
  return false;
}

PointCloud readPly(const std::string& path, std::string_view data) {
  struct Element {
    std::string name;
    std::size_t count = 0;
    std::vector<std::pair<std::string, Scalar>> props;
    bool has_list = false;
  };
  std::vector<Element> elements;
  std::string format;
  std::size_t pos = 0;
  nextLine(data, pos);  // "ply"
  bool ended = false;
  while (pos < data.size()) {
    const std::string_view line = nextLine(data, pos);
    const auto t = tokens(line);
    if (t.empty()) continue;
    if (t[0] == "end_header") {
      ended = true;
      break;
    }
    if (t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "format") {
      if (t.size() < 2) corrupt(path, "PLY format line is incomplete");
      format = std::string(t[1]);
    } else if (t[0] == "element") {
      Element e;
      if (t.size() != 3 || !parseCount(t[2], e.count))
        corrupt(path, "bad PLY element line '" + std::string(line) + "'");
      e.name = std::string(t[1]);
      elements.push_back(e);
    } else if (t[0] == "property") {
      if (elements.empty()) corrupt(path, "PLY property before any element");
      if (t.size() >= 2 && t[1] == "list") {
        elements.back().has_list = true;
        continue;
      }
      Scalar s;
      if (t.size() != 3 || !plyType(t[1], s))
        corrupt(path, "bad PLY property line '" + std::string(line) + "'");
      elements.back().props.emplace_back(std::string(t[2]), s);
    } else {
      corrupt(path, "unknown PLY header keyword '" + std::string(t[0]) + "'");
    }
  }
  if (!ended) corrupt(path, "PLY header has no end_header (truncated?)");
  if (format != "ascii" && format != "binary_little_endian")
    corrupt(path, "PLY format '" + format + "' is not supported (ascii or binary_little_endian)");
  const bool binary = format == "binary_little_endian";

  std::size_t skip_bytes = 0, skip_lines = 0;
  const Element* vertex = nullptr;
  for (const auto& e : elements) {
    if (e.name == "vertex") {
      vertex = &e;
      break;
    }
    if (e.has_list)
      corrupt(path, "PLY element '" + e.name + "' with list properties before the vertices is not supported");
    for (const auto& p : e.props) {
      std::size_t bytes = 0;
      if (__builtin_mul_overflow(static_cast<std::size_t>(p.second.size), e.count, &bytes) ||
          __builtin_add_overflow(skip_bytes, bytes, &skip_bytes))
        corrupt(path, "PLY element '" + e.name + "' claims more data than any file holds");
    }
    skip_lines = e.count > data.size() ? data.size() : skip_lines + e.count;  // each takes a line at least
  }
  if (!vertex) corrupt(path, "PLY file has no vertex element");
  if (vertex->has_list) corrupt(path, "PLY vertex element has a list property");
  if (vertex->count == 0) corrupt(path, "PLY file holds no vertices");
  std::size_t stride = 0, off[3] = {0, 0, 0}, idx[3] = {0, 0, 0};
  Scalar type[3];
  bool found[3] = {false, false, false};
  for (std::size_t i = 0; i < vertex->props.size(); ++i) {
    for (int a = 0; a < 3; ++a)
      if (vertex->props[i].first == std::string(1, static_cast<char>('x' + a))) {
        off[a] = stride;
        idx[a] = i;
        type[a] = vertex->props[i].second;
        found[a] = true;
      }
    stride += static_cast<std::size_t>(vertex->props[i].second.size);
  }
  if (!found[0] || !found[1] || !found[2]) corrupt(path, "PLY vertices lack x, y or z");

  // The file's own size bounds what is reserved (see the PCD reader).
  const std::size_t remaining = data.size() - pos;
  PointCloud cloud;
  cloud.reserve(
      std::min(vertex->count, remaining / (binary ? std::max<std::size_t>(stride, 1)
                                                  : std::max<std::size_t>(2 * vertex->props.size(), 2))));
  if (binary) {
    if (!littleEndianHost()) corrupt(path, "little-endian PLY on a big-endian host is not supported");
    if (stride == 0 || vertex->count > remaining / stride || skip_bytes > remaining - vertex->count * stride)
      corrupt(path, "truncated binary PLY data (" + std::to_string(remaining) + " bytes for " +
                        std::to_string(vertex->count) + " vertices of " + std::to_string(stride) + " bytes)");
    const std::size_t need = skip_bytes + vertex->count * stride;
    if (data.size() - pos < need)
      corrupt(path, "truncated binary PLY data (" + std::to_string(data.size() - pos) + " of " +
                        std::to_string(need) + " bytes)");
    const char* base = data.data() + pos + skip_bytes;
    for (std::size_t i = 0; i < vertex->count; ++i) {
      const char* rec = base + i * stride;
      keep(cloud, readScalar(rec + off[0], type[0]), readScalar(rec + off[1], type[1]),
           readScalar(rec + off[2], type[2]));
    }
  } else {
    for (std::size_t i = 0; i < skip_lines && pos < data.size(); ++i) nextLine(data, pos);
    std::size_t read = 0;
    while (pos < data.size() && read < vertex->count) {
      const auto t = tokens(nextLine(data, pos));
      if (t.empty()) continue;
      if (t.size() != vertex->props.size())
        corrupt(path, "PLY vertex " + std::to_string(read) + " has " + std::to_string(t.size()) +
                          " values, expected " + std::to_string(vertex->props.size()));
      double v[3];
      for (int a = 0; a < 3; ++a)
        if (!parseDouble(t[idx[a]], v[a]))
          corrupt(path, "PLY vertex " + std::to_string(read) + " has a non-numeric value");
      keep(cloud, v[0], v[1], v[2]);
      ++read;
    }
    if (read < vertex->count)
      corrupt(path, "truncated ASCII PLY data (" + std::to_string(read) + " of " +
                        std::to_string(vertex->count) + " vertices)");
  }
  if (cloud.empty()) corrupt(path, "holds no valid points");
  return cloud;
}

// ---- plain text: one "x y z" per line (OctoMap's scan format; an optional leading NODE line) ---
PointCloud readText(const std::string& path, std::string_view data) {
  if (data.find('\0') != std::string_view::npos) corrupt(path, "is binary data of an unknown format");
  PointCloud cloud;
  std::size_t pos = 0, line_no = 0, points = 0;
  while (pos < data.size()) {
    const std::string_view line = nextLine(data, pos);
    ++line_no;
    const auto t = tokens(line);
    if (t.empty() || t[0].front() == '#') continue;
    if (t[0] == "NODE") {
      // OctoMap's scan-graph text format starts a scan with "NODE x y z roll pitch yaw"; a single
      // scan is read in its own frame, several would need their poses applied
      if (points > 0)
        corrupt(path, "line " + std::to_string(line_no) + ": a second NODE (scan graphs are not supported)");
      continue;
    }
    if (t.size() < 3) corrupt(path, "line " + std::to_string(line_no) + " has fewer than three numbers");
    double v[3];
    for (int a = 0; a < 3; ++a)
      if (!parseDouble(t[a], v[a]))
        corrupt(path, "line " + std::to_string(line_no) + " is not 'x y z' (unknown format?)");
    keep(cloud, v[0], v[1], v[2]);
    ++points;
  }
  if (cloud.empty()) corrupt(path, points == 0 ? "is empty" : "holds no valid points");
  return cloud;
}

}  // namespace

PointCloud readPointCloud(const std::string& path) {
  std::string data = readAll(path);
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const bool bz_magic = startsWith(data, "BZh");
  if (ext == ".bz2" && !bz_magic) corrupt(path, "is not bzip2 data");
  if (bz_magic) data = detail::bunzip(data, "point cloud '" + path + "'");
  if (data.empty()) corrupt(path, "is empty");
  const std::string_view view(data);
  if (startsWith(view, "ply\n") || startsWith(view, "ply\r\n")) return readPly(path, view);
  // PCD: optional '#' comment lines, then VERSION or FIELDS
  std::size_t pos = 0;
  while (pos < view.size()) {
    const std::size_t before = pos;
    const std::string_view line = nextLine(view, pos);
    if (!line.empty() && line.front() == '#') continue;
    if (startsWith(line, "VERSION") || startsWith(line, "FIELDS")) return readPcd(path, view);
    pos = before;
    break;
  }
  return readText(path, view);
}

void writePly(const std::string& path, const PointCloud& points) {
  AtomicFile file(path);
  std::ofstream& out = file.stream();
  out << "ply\nformat binary_little_endian 1.0\nelement vertex " << points.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  const bool swap = !littleEndianHost();
  std::vector<char> buf(points.size() * 12);
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::memcpy(&buf[i * 12], points[i].data(), 12);
    if (swap)
      for (int a = 0; a < 3; ++a) std::reverse(&buf[i * 12 + 4 * a], &buf[i * 12 + 4 * a + 4]);
  }
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  file.commit();
}

}  // namespace vantage::io
