// Bad input to every command that reads files: malformed, truncated, empty, huge (headers claiming
// 10^12 points or nodes, an octree deeper than 16 levels), non-finite (NaN poses, points, log-odds,
// resolutions) and wrong-type files. Each gets one line `vantage: error: ...` naming the file and
// what is wrong, status 2, and leaves no output behind. docs/RELIABILITY.md lists them all.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "test_util.hpp"

#ifdef VANTAGE_CLI_PATH

using vantage::test::quoted;
using vantage::test::runCli;
using vantage::test::writeFile;

namespace {

namespace fs = std::filesystem;

std::string floats(std::initializer_list<float> v) {
  std::string s(v.size() * sizeof(float), '\0');
  std::memcpy(s.data(), std::data(v), s.size());
  return s;
}

std::string repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

const std::string kPcdXyz = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
const std::string kPlyXyz = "property float x\nproperty float y\nproperty float z\nend_header\n";
const std::string kBt = "# Octomap OcTree binary file\nid OcTree\n";
const std::string kOt = "# Octomap OcTree file\nid OcTree\n";

struct BadFile {
  const char* name;     ///< the file's name in the scratch directory
  std::string content;  ///< what it holds
  const char* what;     ///< what the error must say
};

/// Runs `vantage <command>` with {} replaced by the bad file's path and checks the one-line error;
/// `output` (relative to dir) must not exist afterwards.
void expectOneLineError(const fs::path& dir, const std::string& command, const BadFile& bad,
                        const std::string& output) {
  const fs::path file = dir / bad.name;
  writeFile(file, bad.content);
  std::string args = command;
  args.replace(args.find("{}"), 2, quoted(file));
  const auto r =
      runCli(args, dir.filename().string());  // one capture file per test case: ctest runs them at once
  INFO("vantage " << args << "\n-> status " << r.status << ", stderr: " << r.err);
  CHECK(r.status == 2);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK_THAT(r.err, Catch::StartsWith("vantage: error: "));
  CHECK_THAT(r.err, Catch::Contains(bad.name));
  CHECK_THAT(r.err, Catch::Contains(bad.what));
  CHECK(r.out.empty());
  if (!output.empty()) CHECK_FALSE(fs::exists(dir / output));
}

}  // namespace

TEST_CASE("vantage map: bad point clouds get one line naming the file, status 2, no map written",
          "[integration]") {
  const auto dir = vantage::test::scratchDir("bad-input-map");
  const std::string nine = floats({1, 2, 3, 4, 5, 6, 7, 8, 9});
  const std::vector<BadFile> files = {
      {"empty.pcd", "", "is empty"},
      {"empty.ply.bz2", "", "not bzip2"},
      {"malformed.pcd", kPcdXyz + "WIDTH three\nPOINTS 3\nDATA ascii\n1 2 3\n", "bad PCD header line"},
      {"malformed.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x y\nend_header\n1\n",
       "bad PLY property line"},
      {"malformed.xyz", "1 2 3\n4 five 6\n", "line 2"},
      {"truncated-binary.pcd", kPcdXyz + "WIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA binary\n" + nine.substr(0, 20),
       "truncated binary PCD"},
      {"truncated-compressed.pcd", kPcdXyz + "WIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA binary_compressed\n\x05",
       "truncated binary_compressed PCD"},
      {"truncated.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 3\n" + kPlyXyz + nine.substr(0, 30),
       "truncated binary PLY"},
      {"truncated-header.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n",
       "no end_header"},
      {"truncated.xyz.bz2", std::string("BZh91AY&SY") + std::string(40, '\x17'),
       "corrupt or truncated bzip2"},
      {"huge.pcd", kPcdXyz + "WIDTH 1000000000000\nHEIGHT 1\nPOINTS 1000000000000\nDATA binary\n" + nine,
       "truncated binary PCD"},
      {"huge-ascii.pcd", kPcdXyz + "WIDTH 1000000000000\nHEIGHT 1\nPOINTS 1000000000000\nDATA ascii\n1 2 3\n",
       "truncated ASCII PCD"},
      {"huge-compressed.pcd",
       kPcdXyz + "WIDTH 1000000000000\nHEIGHT 1\nPOINTS 1000000000000\nDATA binary_compressed\n" +
           std::string("\x03\x00\x00\x00\x00\x10\xa5\xd4\xe0\xff\x00", 11),
       "binary_compressed PCD unpacks to"},
      {"huge.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\n" + kPlyXyz + nine,
       "truncated binary PLY"},
      {"huge-ascii.ply", "ply\nformat ascii 1.0\nelement vertex 1000000000000\n" + kPlyXyz + "1 2 3\n",
       "truncated ASCII PLY"},
      {"nan-points.pcd", kPcdXyz + "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\nnan 1 2\n3 nan 4\n",
       "no valid points"},
      {"nan-points.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 1\n" + kPlyXyz +
           floats({std::numeric_limits<float>::quiet_NaN(), 1, 2}),
       "no valid points"},
      {"inf-points.xyz", "inf 1 2\n1 -inf 2\nnan nan nan\n", "no valid points"},
      {"wrong-type.pcd",
       kPcdXyz.substr(0, kPcdXyz.find("TYPE")) + "TYPE F F Q\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
       "unsupported PCD TYPE/SIZE"},
      {"wrong-type.ply",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty "
       "quaternion z\nend_header\n1 2 3\n",
       "bad PLY property line"},
      {"wrong-format.ply",
       "ply\nformat binary_big_endian 1.0\nelement vertex 1\n" + kPlyXyz + nine.substr(0, 12),
       "not supported"},
      {"octree.bt", kBt + "size 1\nres 0.1\ndata\n" + std::string("\0\0", 2),
       "binary data of an unknown format"},
      {"words.txt", "x y z\nhello world again\n", "not 'x y z'"},
  };
  for (const auto& bad : files)
    expectOneLineError(dir, "map --cloud {} --out \"" + (dir / "m.bt").string() + "\"", bad, "m.bt");

  // A NaN sensor origin is refused before the cloud is read.
  writeFile(dir / "ok.xyz", "1 2 3\n");
  const auto r =
      runCli("map --cloud " + quoted(dir / "ok.xyz") + " --origin nan,0,0 --out " + quoted(dir / "m.bt"),
             dir.filename().string());
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("--origin must be three finite numbers"));
  CHECK_FALSE(fs::exists(dir / "m.bt"));
}

TEST_CASE(
    "vantage score: bad maps and candidate files get one line naming the file, status 2, no CSV written",
    "[integration]") {
  const auto dir = vantage::test::scratchDir("bad-input-score");
  const auto bt = vantage::test::dataDir() / "octree_bt" / "geb079.bt";
  const std::string real_bt = vantage::test::readFile(bt);
  const std::string leaf_ot = floats({1.0f}) + std::string(1, '\0');
  const std::vector<BadFile> maps = {
      {"empty.bt", "", "not an OctoMap file"},
      {"malformed.bt", kBt + "size 3\nres 0.1\n", "no 'data' line"},
      {"malformed-size.ot", kOt + "size -3\nres 0.1\ndata\n" + leaf_ot, "'size' must be a number of nodes"},
      {"truncated.bt", real_bt.substr(0, real_bt.size() / 2), "truncated node data"},
      {"truncated.ot", kOt + "size 3\nres 0.1\ndata\n" + floats({1.0f}) + "\x03" + leaf_ot,
       "truncated node data"},
      {"huge.bt", kBt + "size 1000000000000\nres 0.1\ndata\n" + std::string("\x01\x00", 2), "too large"},
      {"huge-count.bt", kBt + "size 4000000000\nres 0.1\ndata\n" + std::string("\x01\x00", 2),
       "header says 4000000000 nodes, the data holds 2"},
      // 17 inner nodes in a chain: one level more than OcTree's 16.
      {"deep.bt",
       kBt + "size 19\nres 0.1\ndata\n" + repeat(std::string("\x03\x00", 2), 17) + std::string("\x01\x00", 2),
       "deeper than the tree's 16 levels"},
      {"deep.ot", kOt + "size 19\nres 0.1\ndata\n" + repeat(floats({0.0f}) + "\x01", 18) + leaf_ot,
       "deeper than the tree's 16 levels"},
      {"nan-res.bt", kBt + "size 2\nres nan\ndata\n" + std::string("\x01\x00", 2),
       "'res' must be a finite number"},
      {"zero-res.ot", kOt + "size 1\nres 0\ndata\n" + leaf_ot, "resolution 0.000000 m is outside"},
      {"nan-log-odds.ot",
       kOt + "size 1\nres 0.1\ndata\n" + floats({std::numeric_limits<float>::quiet_NaN()}) +
           std::string(1, '\0'),
       "non-finite log-odds"},
      {"childless.bt", kBt + "size 2\nres 0.1\ndata\n" + std::string("\x03\x00\x00\x00", 4),
       "inner node has no children"},
      {"wrong-type.ot", "# Octomap OcTree file\nid ColorOcTree\nsize 1\nres 0.1\ndata\n" + leaf_ot + "abc",
       "type 'ColorOcTree', expected OcTree"},
      {"cloud.bt", kPcdXyz + "WIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n", "not an OctoMap file"},
  };
  writeFile(dir / "ok.csv", "x,y,z,yaw\n0,0,0.6,0\n");
  const std::string out = " --out \"" + (dir / "scores.csv").string() + "\"";
  for (const auto& bad : maps)
    expectOneLineError(dir, "score --map {} --candidates " + quoted(dir / "ok.csv") + out, bad, "scores.csv");

  const std::vector<BadFile> candidates = {
      {"empty.csv", "", "empty file"},
      {"malformed.csv", "x,y,z,yaw\n1;2;3;4\n", "expected 4 fields"},
      {"truncated.csv", "x,y,z,yaw\n0,0,0.6,0\n1,1", "expected 4 fields"},
      {"header-only.csv", "x,y,z,yaw\n", "no candidate rows"},
      {"huge-number.csv", "x,y,z,yaw\n1e999,0,0.6,0\n", "is not a number"},
      {"nan-pose.csv", "x,y,z,yaw\n0,nan,0.6,0\n", "not finite"},
      {"inf-yaw.csv", "x,y,z,yaw\n0,0,0.6,inf\n", "not finite"},
      {"wrong-type.csv", "x,y,z,yaw\n0,0,0.6,north\n", "'north' is not a number"},
      {"binary.csv", std::string("\x89PNG\r\n\x1a\n\0\0", 10), "got '\\x89PNG'"},
  };
  for (const auto& bad : candidates)
    expectOneLineError(dir, "score --map " + quoted(bt) + " --candidates {}" + out, bad, "scores.csv");
}

TEST_CASE(
    "vantage scene, scan, survey and coverage: bad scene files get one line naming the file, status 2, no "
    "output",
    "[integration]") {
  const auto dir = vantage::test::scratchDir("bad-input-scene");
  writeFile(dir / "m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  writeFile(dir / "bad.obj", "garbage ( not a mesh \x01\x02");
  writeFile(dir / "empty.obj", "");
  const std::vector<BadFile> scenes = {
      {"empty.yaml", "", "is empty"},
      {"malformed.yaml", "object: [\n", "is not valid YAML"},
      {"truncated.yaml", "object:\n  mesh: m.obj\nstart: [0, 0", "is not valid YAML"},
      {"no-start.yaml", "object: {mesh: m.obj}\n", "key 'start' is missing"},
      {"huge.yaml", "object: {mesh: m.obj, scale: 1e400}\nstart: [0, 0, 0]\n", "must be a number"},
      {"nan-start.yaml", "object: {mesh: m.obj}\nstart: [.nan, 0, 0]\n", "key 'start[0]' must be finite"},
      {"inf-margin.yaml", "object: {mesh: m.obj}\nroi_margin: .inf\nstart: [0, 0, 0]\n", "must be finite"},
      {"wrong-type.yaml", "object: {mesh: m.obj}\nstart: hello\n", "must be a list of 3 numbers"},
      {"list-key.yaml", "? [a]\n: 1\nobject: {mesh: m.obj}\nstart: [0, 0, 0]\n", "a key that is a list"},
      {"missing-mesh.yaml", "object: {mesh: nowhere.obj}\nstart: [0, 0, 0]\n", "does not exist"},
      {"binary.yaml",
       std::string("\x7f"
                   "ELF\x02\x01\x01\0\0\0",
                   10),
       "is not valid YAML"},
  };
  for (const auto& bad : scenes) {
    expectOneLineError(dir, "scene info {}", bad, "");
    expectOneLineError(dir, "scene export {} --out \"" + (dir / "out" / "scene.yaml").string() + "\"", bad,
                       "out");
    expectOneLineError(dir, "scan --scene {} --pose 0,0,0 --out \"" + (dir / "scan").string() + "\"", bad,
                       "scan");
    expectOneLineError(dir, "survey --scene {} --pose 0,0,0 --out \"" + (dir / "survey.bt").string() + "\"",
                       bad, "survey.bt");
  }
  // A mesh that is not one: the error names the mesh.
  for (const auto& [mesh, what] :
       {std::pair{"bad.obj", "not a Wavefront OBJ"}, std::pair{"empty.obj", "empty.obj"}}) {
    const BadFile scene{"bad-mesh.yaml", std::string("object: {mesh: ") + mesh + "}\nstart: [0, 0, 0]\n",
                        what};
    writeFile(dir / scene.name, scene.content);
    const auto r = runCli("scene info " + quoted(dir / scene.name), dir.filename().string());
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_THAT(r.err, Catch::Contains(mesh));
  }
  // coverage reads a scene and a cloud: a bad cloud is named.
  writeFile(dir / "ok.yaml", "object: {mesh: m.obj}\nstart: [0, -5, 0]\n");
  expectOneLineError(dir, "coverage --scene " + quoted(dir / "ok.yaml") + " --cloud {}",
                     {"nan-cloud.xyz", "nan nan nan\n", "no valid points"}, "");
  expectOneLineError(dir, "coverage --scene {} --cloud " + quoted(dir / "nan-cloud.xyz"),
                     {"nan-start2.yaml", "object: {mesh: m.obj}\nstart: [0, .nan, 0]\n", "must be finite"},
                     "");
}

TEST_CASE(
    "vantage simulate and experiments: bad --config files get one line naming the file, status 2, no output",
    "[integration]") {
  const auto dir = vantage::test::scratchDir("bad-input-config");
  const std::vector<BadFile> configs = {
      {"malformed.yaml", "ig: {angular_step_deg: 3\n", "not valid YAML"},
      {"truncated.yaml", "ig:\n  angular_step_deg: \"3", "not valid YAML"},
      {"not-a-map.yaml", "- 1\n- 2\n", "must be a YAML mapping"},
      {"huge.yaml", "mission:\n  max_scans: 100000000000000000000\n", "must be an integer"},
      {"huge-real.yaml", "ig:\n  angular_step_deg: 1e400\n", "must be a finite number"},
      {"nan.yaml", "ig:\n  angular_step_deg: .nan\n", "must be a finite number"},
      {"wrong-type.yaml", "ig:\n  angular_step_deg: [1, 2]\n", "must be a single value, got a list"},
      {"wrong-word.yaml", "ig:\n  angular_step_deg: fine\n", "must be a finite number"},
      {"unknown-key.yaml", "ig:\n  angular_stepdeg: 3\n", "unknown configuration key 'ig.angular_stepdeg'"},
      {"list-key.yaml", "{[a]: 1}\n", "a key is a list or a mapping"},
      {"binary.yaml", std::string("\0\x01\x02\xff", 4), "must be a YAML mapping"},
  };
  for (const auto& bad : configs) {
    expectOneLineError(
        dir,
        "simulate --scene car --max-scans 1 --threads 1 --config {} --out \"" + (dir / "sim").string() + "\"",
        bad, "sim");
    expectOneLineError(
        dir,
        "experiments compare --scenes car --seeds 1 --max-scans 1 --threads 1 --config {} --out \"" +
            (dir / "cmp").string() + "\"",
        bad, "cmp");
  }
}

#endif
