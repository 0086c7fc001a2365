// Point cloud files: the real fixtures at their stated sizes, every format round-trip, and one-line
// errors for corrupt, truncated, empty and wrong-format files.
#include <catch2/catch.hpp>

#include <bzlib.h>

#include <cstdint>
#include <cstring>

#include "test_util.hpp"
#include "vantage/io/point_cloud_io.hpp"
#include "vantage/kernels/error.hpp"

using vantage::PointCloud;
using vantage::io::readPointCloud;
using vantage::test::dataDir;
using vantage::test::scratchDir;
using vantage::test::writeFile;

namespace {

std::string bzip(const std::string& raw) {
  std::vector<char> out(raw.size() + raw.size() / 100 + 1000);
  auto len = static_cast<unsigned>(out.size());
  REQUIRE(BZ2_bzBuffToBuffCompress(out.data(), &len, const_cast<char*>(raw.data()),
                                   static_cast<unsigned>(raw.size()), 9, 0, 0) == BZ_OK);
  return std::string(out.data(), len);
}

std::string binaryFloats(const std::vector<float>& v) {
  std::string s(v.size() * 4, '\0');
  std::memcpy(s.data(), v.data(), s.size());
  return s;
}

/// The error message of reading path; empty when it did not throw InputError.
std::string inputError(const std::filesystem::path& path) {
  try {
    (void)readPointCloud(path.string());
  } catch (const vantage::InputError& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST_CASE("OctoMap's real scan.dat.bz2 loads with all 88 206 points", "[integration]") {
  const PointCloud c = readPointCloud((dataDir() / "lidar_octomap_scan" / "scan.dat.bz2").string());
  REQUIRE(c.size() == 88206);  // PROVENANCE.txt
  CHECK(c.front().x() == Approx(-0.0434742f));
  CHECK(c.front().y() == Approx(-4.82982f));
  float zmax = -1e9f;
  for (const auto& p : c) zmax = std::max(zmax, p.z());
  CHECK(zmax == Approx(10.11).margin(0.01));
}

TEST_CASE("the real HDL-32 binary PCD loads without its zero-range points", "[integration]") {
  const PointCloud c = readPointCloud((dataDir() / "lidar_hdl32" / "251370668.pcd").string());
  CHECK(c.size() == 64056);  // 69 088 records, 5 032 of them at range 0
  double rmax = 0;
  for (const auto& p : c) {
    CHECK(p.norm() > 0.0f);
    rmax = std::max(rmax, static_cast<double>(p.norm()));
  }
  CHECK(rmax == Approx(77.6).margin(0.1));
}

TEST_CASE("PCD ASCII with extra fields and COUNT, PLY ASCII and binary, text round-trip", "[unit]") {
  const auto dir = scratchDir("pcio-formats");
  // x y z at non-leading offsets, a 3-wide normal field, a double field, NaN and a zero point dropped
  writeFile(dir / "a.pcd",
            "# .PCD v0.7\nVERSION 0.7\nFIELDS intensity x y z normal\nSIZE 4 4 4 8 4\nTYPE U F F F F\nCOUNT "
            "1 1 1 1 3\n"
            "WIDTH 4\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\nDATA ascii\n"
            "7 1 2 3 0 0 1\n8 nan 2 3 0 0 1\n9 0 0 0 0 0 1\n10 -4.5 5 6.25 0 1 0\n");
  PointCloud a = readPointCloud((dir / "a.pcd").string());
  REQUIRE(a.size() == 2);
  CHECK(a[1] == Eigen::Vector3f(-4.5f, 5.0f, 6.25f));

  // binary PCD with double x y z and a uint8 field between them
  std::string bin =
      "VERSION 0.7\nFIELDS x ring y z\nSIZE 8 1 8 8\nTYPE F U F F\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS "
      "2\nDATA binary\n";
  for (const double v : {1.5, 2.5}) {
    double xyz[3] = {v, -v, 2 * v};
    bin.append(reinterpret_cast<const char*>(&xyz[0]), 8);
    bin.push_back('\x05');
    bin.append(reinterpret_cast<const char*>(&xyz[1]), 16);
  }
  writeFile(dir / "b.pcd", bin);
  PointCloud b = readPointCloud((dir / "b.pcd").string());
  REQUIRE(b.size() == 2);
  CHECK(b[1] == Eigen::Vector3f(2.5f, -2.5f, 5.0f));

  writeFile(dir / "c.ply",
            "ply\nformat ascii 1.0\ncomment x\nelement vertex 3\nproperty double x\nproperty uchar "
            "red\nproperty double y\n"
            "property double z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
            "1 255 2 3\n4 0 5 6\n0 0 0 0\n3 0 1 2\n");
  PointCloud c = readPointCloud((dir / "c.ply").string());
  REQUIRE(c.size() == 2);
  CHECK(c[1] == Eigen::Vector3f(4, 5, 6));

  PointCloud cloud = {{1.25f, -2.0f, 3.0f}, {0.1f, 0.2f, 0.3f}, {-7.0f, 8.5f, 1e-3f}};
  vantage::io::writePly((dir / "d.ply").string(), cloud);
  CHECK(readPointCloud((dir / "d.ply").string()) == cloud);

  writeFile(dir / "e.txt", "NODE 0 0 0 0 0 0\n1 2 3\n# comment\n\n4.5 5 6 99\r\n");
  CHECK(readPointCloud((dir / "e.txt").string()) == PointCloud{{1, 2, 3}, {4.5f, 5, 6}});
  writeFile(dir / "e.txt.bz2", bzip("1 2 3\n4 5 6\n"));
  CHECK(readPointCloud((dir / "e.txt.bz2").string()).size() == 2);
  writeFile(dir / "d.ply.bz2", bzip(vantage::test::readFile(dir / "d.ply")));
  CHECK(readPointCloud((dir / "d.ply.bz2").string()) == cloud);
}

TEST_CASE("binary_compressed PCD: PCL's LZF layout, one field after another", "[unit]") {
  const auto dir = scratchDir("pcio-lzf");
  // Four points: x all 1.0 (a literal float, then a 12-byte back reference 4 bytes back), y and z
  // as literal runs; the uncompressed layout is x x x x y y y y z z z z.
  std::string lzf;
  const std::string one = binaryFloats({1.0f});
  lzf += '\x03' + one;
  lzf += std::string("\xe0\x03\x03", 3);  // length 7 + 3 + 2 = 12, offset 3 + 1
  lzf += '\x0f' + binaryFloats({2, 3, 4, 5});
  lzf += '\x0f' + binaryFloats({-1, -2, -3, -4});
  std::string file =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 4\nHEIGHT 1\nPOINTS 4\nDATA "
      "binary_compressed\n";
  const std::uint32_t sizes[2] = {static_cast<std::uint32_t>(lzf.size()), 48};
  file.append(reinterpret_cast<const char*>(sizes), 8);
  writeFile(dir / "c.pcd", file + lzf);
  const PointCloud c = readPointCloud((dir / "c.pcd").string());
  CHECK(c == PointCloud{{1, 2, -1}, {1, 3, -2}, {1, 4, -3}, {1, 5, -4}});
  // The same with one byte of the compressed data missing.
  writeFile(dir / "short.pcd", file + lzf.substr(0, lzf.size() - 1));
  CHECK_THROWS_WITH(readPointCloud((dir / "short.pcd").string()),
                    Catch::Contains("truncated binary_compressed"));
}

TEST_CASE("corrupt, truncated, empty and wrong-format point clouds give one-line errors", "[unit]") {
  const auto dir = scratchDir("pcio-bad");
  CHECK_THROWS_AS(readPointCloud((dir / "missing.pcd").string()), vantage::FileError);

  const std::string pcd_head =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA binary\n";
  const std::string ply_head =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty "
      "float z\nend_header\n";
  const std::string nine = binaryFloats({1, 2, 3, 4, 5, 6, 7, 8, 9});
  const std::string real = vantage::test::readFile(dataDir() / "lidar_octomap_scan" / "scan.dat.bz2");
  const struct {
    const char* name;
    std::string content;
    const char* expect;
  } cases[] = {
      {"empty.pcd", "", "is empty"},
      {"blank.txt", "\n\n# nothing\n", "is empty"},
      {"trunc.pcd", pcd_head + nine.substr(0, 20), "truncated binary PCD"},
      {"trunc-ascii.pcd",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n1 2 3\n",
       "truncated ASCII PCD"},
      {"noheader.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4", "no DATA line"},
      {"noz.pcd",
       "VERSION 0.7\nFIELDS x y i\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
       "lack x, y or z"},
      {"mismatch.pcd",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
       "different lengths"},
      {"compressed.pcd",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA binary_compressed\n",
       "truncated binary_compressed PCD data (no sizes)"},
      {"lzf.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA lzf\n",
       "not supported"},
      // An LZF back reference before the start of the output.
      {"lzf-back.pcd",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA binary_compressed\n" +
           std::string("\x03\x00\x00\x00\x0c\x00\x00\x00\xe0\x03\x03", 11),
       "corrupt binary_compressed PCD data"},
      // 10^9 points of 12 bytes claimed to unpack from 3 bytes: refused before any allocation.
      {"lzf-bomb.pcd",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 100000000\nPOINTS 100000000\nDATA "
       "binary_compressed\n" +
           std::string("\x03\x00\x00\x00\x00\x8c\x86\x47\xe0\xff\x00", 11),
       "more than LZF can produce"},
      // Header numbers that wrap 64-bit arithmetic.
      {"count-wrap.pcd",
       "VERSION 0.7\nFIELDS a x y z\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 4611686018427387902 1 1 1\nWIDTH "
       "1\nPOINTS "
       "1\nDATA ascii\n1 2 3\n",
       "overflow"},
      {"size-huge.pcd",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4294967300 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
       "unsupported PCD TYPE/SIZE"},
      {"grid-wrap.pcd",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 9223372036854775809\nHEIGHT 2\nPOINTS "
       "2\nDATA ascii\n1 2 3\n4 5 6\n",
       "overflows"},
      {"element-wrap.ply",
       "ply\nformat binary_little_endian 1.0\nelement junk 4611686018427387904\nproperty int k\nelement "
       "vertex 1\n"
       "property float x\nproperty float y\nproperty float z\nend_header\n" +
           nine.substr(0, 12),
       "claims more data"},
      {"trunc.ply", ply_head + nine.substr(0, 30), "truncated binary PLY"},
      // Headers claiming 10^12 points over a few bytes: an error from the file's size, no allocation.
      {"huge.pcd",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1000000000000\nHEIGHT 1\nPOINTS "
       "1000000000000\nDATA binary\n" +
           nine,
       "truncated binary PCD"},
      {"huge-ascii.pcd",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1000000000000\nHEIGHT 1\nPOINTS "
       "1000000000000\nDATA ascii\n1 2 3\n",
       "truncated ASCII PCD"},
      {"huge.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\nproperty float "
       "y\nproperty float z\nend_header\n" +
           nine,
       "truncated binary PLY"},
      {"huge-ascii.ply",
       "ply\nformat ascii 1.0\nelement vertex 1000000000000\nproperty float x\nproperty float y\nproperty "
       "float z\nend_header\n1 2 3\n",
       "truncated ASCII PLY"},
      {"bigend.ply", "ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty float x\nend_header\n",
       "not supported"},
      {"nohead.ply", "ply\nformat ascii 1.0\nelement vertex 1\n", "no end_header"},
      {"noverts.ply",
       "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float "
       "z\nend_header\n",
       "no vertices"},
      {"zeros.ply", ply_head + binaryFloats({0, 0, 0, 0, 0, 0, 0, 0, 0}), "no valid points"},
      {"words.txt", "hello world again\n", "not 'x y z'"},
      {"short.txt", "1 2\n", "fewer than three"},
      {"binary.dat",
       std::string("\x7f"
                   "ELF\0\0\x01\x02",
                   8),
       "unknown format"},
      {"notbz.txt.bz2", "1 2 3\n", "not bzip2"},
      {"trunc.dat.bz2", real.substr(0, real.size() / 2), "corrupt or truncated bzip2"},
      {"garbled.dat.bz2", std::string("BZh91AY&SY") + std::string(200, 'x'), "corrupt or truncated bzip2"},
  };
  for (const auto& k : cases) {
    INFO(k.name);
    writeFile(dir / k.name, k.content);
    const std::string msg = inputError(dir / k.name);
    CHECK_THAT(msg, Catch::Contains(k.expect));
    CHECK_THAT(msg, Catch::Contains(k.name));
    CHECK(msg.find('\n') == std::string::npos);
  }
}
