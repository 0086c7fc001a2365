// `vantage score`: output format, bitwise determinism across thread counts, one-line errors.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include <nlohmann/json.hpp>
#include <octomap/OcTree.h>
#include "test_util.hpp"
#include "vantage/engine/occupancy_map.hpp"

using vantage::test::lineCount;
using vantage::test::runCli;

namespace {

std::string mapPath() {
  return "\"" + (vantage::test::dataDir() / "octree_bt" / "geb079.bt").string() + "\"";
}

std::string writeCandidates(const std::string& dir, const std::string& name, const std::string& text) {
  const auto path = vantage::test::scratchDir(dir) / name;
  vantage::test::writeFile(path, text);
  return "\"" + path.string() + "\"";
}

const char* kCandidates =
    "x,y,z,yaw\n0,0,0.7,0\n5,2,1.0,1.2\n15,-3,0.5,3\n-2,4,1.1,-0.5\n22.5,1.25,0.9,2.2\n8,-6,1.4,0.1\n";

}  // namespace

TEST_CASE("vantage score writes one round-trip CSV row per candidate", "[integration]") {
  const auto cands = writeCandidates("score-format", "c.csv", kCandidates);
  const auto r =
      runCli("score --map " + mapPath() + " --candidates " + cands + " --step 6 --gain rse", "score-format");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.err.empty());
  CHECK(lineCount(r.out) == 7);
  CHECK_THAT(r.out,
             Catch::StartsWith("index,x,y,z,yaw,gain,gain_per_ray,rays\n0,0,0,0.69999999999999996,0,"));
  CHECK_THAT(r.out, Catch::Contains(",1080\n"));  // 6° step: 18 × 60 rays
  // A non-trivial gain for the candidate next to the building, under the default model (frontier
  // weight: a ray counts (r / 10 m)², so it is small at this range) and under the paper model.
  auto gainOf = [](const std::string& out) {
    const auto row = out.substr(out.find("\n1,") + 1);
    const auto fields = row.substr(0, row.find('\n'));
    return std::stod(fields.substr(fields.find(",1.2,") + 5));
  };
  CHECK(gainOf(r.out) > 1.0);
  const auto paper =
      runCli("score --map " + mapPath() + " --candidates " + cands +
                 " --step 6 --gain rse --model paper --unknown-band 0.2,0.8 --frontier-weight 0,0",
             "score-format-paper");
  REQUIRE(paper.status == 0);
  CHECK(gainOf(paper.out) > 10.0);
  CHECK(gainOf(paper.out) != gainOf(r.out));
}

// A small scanned scene (two walls and a floor, two scans, log-odds kept in .ot) so that the
// eight runs below take well under a second each.
std::string smallMapPath() {
  const auto path = vantage::test::scratchDir("score-small-map") / "walls.ot";
  vantage::OccupancyMap map(0.1);
  for (const auto& origin : {octomap::point3d(2.0f, 1.0f, 0.7f), octomap::point3d(6.0f, 3.0f, 0.7f)}) {
    octomap::Pointcloud cloud;
    for (float u = -8.0f; u <= 8.0f; u += 0.05f)
      for (float z = 0.0f; z <= 3.0f; z += 0.05f) {
        cloud.push_back(u, 8.0f, z);   // wall at y = 8
        cloud.push_back(12.0f, u, z);  // wall at x = 12
      }
    for (float x = -4.0f; x <= 12.0f; x += 0.1f)
      for (float y = -4.0f; y <= 8.0f; y += 0.1f) cloud.push_back(x, y, 0.0f);  // floor
    map.tree().insertPointCloud(cloud, origin, 15.0);
  }
  map.save(path.string());
  return "\"" + path.string() + "\"";
}

TEST_CASE("vantage score output is identical for 1, 2 and 4 threads and run to run", "[determinism]") {
  const auto cands = writeCandidates(
      "score-determinism", "c.csv",
      "x,y,z,yaw\n0,0,0.7,0\n5,2,1.0,1.2\n9,5,0.5,3\n-2,4,1.1,-0.5\n10.5,7.25,0.9,2.2\n3,6,1.4,0.1\n");
  const std::string map = smallMapPath();
  for (const std::string gain : {"oa", "rse"}) {
    std::string first;
    for (const std::string threads : {"1", "2", "4", "2"}) {
      const auto r = runCli("score --map " + map + " --candidates " + cands + " --step 2 --gain " + gain +
                                " --threads " + threads,
                            "score-det");
      INFO("gain " << gain << " threads " << threads << ": " << r.err);
      REQUIRE(r.status == 0);
      if (first.empty()) first = r.out;
      CHECK(r.out == first);
    }
    CHECK(lineCount(first) == 7);
    CHECK_THAT(first, Catch::Contains(",9900\n"));  // 2° step: 55 × 180 rays
    if (gain == "oa")
      CHECK(first.find(",0,0,9900\n") == std::string::npos);  // OA sees something from every candidate
  }
  // --out writes the same bytes as stdout.
  const auto dir = vantage::test::scratchDir("score-out");
  const auto out = dir / "scores.csv";
  const auto a =
      runCli("score --map " + map + " --candidates " + cands + " --step 4 --out \"" + out.string() + "\"",
             "score-out");
  const auto b = runCli("score --map " + map + " --candidates " + cands + " --step 4", "score-out2");
  REQUIRE(a.status == 0);
  CHECK(a.out.empty());
  CHECK(vantage::test::readFile(out) == b.out);
}

TEST_CASE("vantage score --stats writes where the time went beside the scores", "[integration]") {
  const auto cands = writeCandidates("score-stats", "c.csv", kCandidates);
  const auto dir = vantage::test::scratchDir("score-stats-out");
  const auto plain = runCli("score --map " + mapPath() + " --candidates " + cands + " --step 6", "score-plain");
  const auto r = runCli("score --map " + mapPath() + " --candidates " + cands + " --step 6 --threads 2 --stats \"" +
                            (dir / "stats.json").string() + "\"",
                        "score-stats");
  INFO(r.err);
  REQUIRE(r.status == 0);
  REQUIRE(plain.status == 0);
  CHECK(r.out == plain.out);  // the scores are what they are without it
  const auto j = nlohmann::json::parse(vantage::test::readFile(dir / "stats.json"));
  const auto map = vantage::OccupancyMap::load((vantage::test::dataDir() / "octree_bt" / "geb079.bt").string());
  CHECK(j["map"]["leaves"].get<std::size_t>() == map.leafCount());
  CHECK(j["map"]["load_seconds"].get<double>() > 0.0);
  CHECK(j["scene"]["leaves"].get<std::size_t>() > 0);
  CHECK(j["scene"]["leaves"].get<std::size_t>() <= map.leafCount());  // those inside the ROI
  // The default model's OA: the grid kernel, whose scene is bricks (boxes are the other kernel's).
  CHECK(j["scene"]["kernel"] == "grid");
  CHECK(j["scene"]["bricks"].get<std::size_t>() > 0);
  CHECK(j["scene"]["mixed_bricks"].get<std::size_t>() > 0);
  CHECK(j["scene"]["mixed_bricks"].get<std::size_t>() <= j["scene"]["bricks"].get<std::size_t>());
  CHECK(j["scene"]["build_seconds"].get<double>() > 0.0);
  CHECK(j["score"]["candidates"] == 6);
  CHECK(j["score"]["rays"] == 6 * 1080);  // 6° step: 18 × 60 rays each
  CHECK(j["score"]["voxels_per_ray"].get<double>() > 1.0);  // the voxels the rays integrated
  CHECK(j["score"]["threads"] == 2);
  CHECK(j["score"]["ranks"] == 1);
  const double seconds = j["score"]["seconds"];
  CHECK(seconds > 0.0);
  CHECK(j["score"]["ns_per_ray"].get<double>() == Approx(1e9 * seconds / (6 * 1080)));
  const double cpu = j["score"]["cpu_seconds"];
  CHECK(cpu > 0.0);
  CHECK(j["score"]["cpu_ns_per_ray"].get<double>() == Approx(1e9 * cpu / (6 * 1080)));
}

TEST_CASE("vantage score rejects bad input with one line and status 2", "[integration]") {
  const auto good = writeCandidates("score-errors", "good.csv", "x,y,z,yaw\n0,0,0.7,0\n");
  const auto dir = vantage::test::scratchDir("score-errors-files");
  vantage::test::writeFile(dir / "header.csv", "x,y,yaw\n0,0,0\n");
  vantage::test::writeFile(dir / "nan.csv", "x,y,z,yaw\n0,nan,0.7,0\n");
  vantage::test::writeFile(dir / "corrupt.bt", "# Octomap OcTree binary file\nres 0.05\ndata\n\x01\x02");
  vantage::test::writeFile(dir / "text.bt", "hello\n");
  auto q = [&](const char* name) { return "\"" + (dir / name).string() + "\""; };
  const std::string m = " --map " + mapPath();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"score --map /no/such/map.bt --candidates " + good, "map.bt"},
      {"score --map " + q("corrupt.bt") + " --candidates " + good, "corrupt"},
      {"score --map " + q("text.bt") + " --candidates " + good, "not an OctoMap"},
      {"score" + m + " --candidates /no/such/c.csv", "c.csv"},
      {"score" + m + " --candidates " + q("header.csv"), "header"},
      {"score" + m + " --candidates " + q("nan.csv"), "nan"},
      {"score" + m + " --candidates " + good + " --roi 1,1,1,0,0,0", "inverted"},
      {"score" + m + " --candidates " + good + " --roi 1,2,3", "6 numbers"},
      {"score" + m + " --candidates " + good + " --step 0", "--step"},
      {"score" + m + " --candidates " + good + " --step -1", "--step"},
      {"score" + m + " --candidates " + good + " --max-range 0", "--max-range"},
      {"score" + m + " --candidates " + good + " --min-visibility -1", "--min-visibility"},
      {"score" + m + " --candidates " + good + " --gain xyz", "xyz"},
      {"score" + m + " --candidates " + good + " --threads -3", "--threads"},
      {"score" + m + " --candidates " + good + " --kernel fast", "fast"},
      {"score" + m + " --candidates " + good + " --kernel grid --model paper", "grid kernel"},
      {"score --candidates " + good, "--map"},
  };
  for (const auto& [args, needle] : cases) {
    const auto r = runCli(args, "score-error");
    INFO("args: " << args << "\nstderr: " << r.err);
    CHECK(r.status == 2);
    CHECK(lineCount(r.err) == 1);
    CHECK_THAT(r.err, Catch::StartsWith("vantage: error: "));
    CHECK_THAT(r.err, Catch::Contains(needle, Catch::CaseSensitive::No));
    CHECK(r.out.empty());
  }
}

#if defined(VANTAGE_CLI_MPI) && defined(VANTAGE_MPIEXEC)
// mpirun -np N vantage score: each rank one contiguous block of candidates, rank 0 writes them all.
TEST_CASE("mpirun -np 2 and 3 vantage score write the bytes one process writes", "[integration]") {
  std::string text = "x,y,z,yaw\n";
  for (int i = 0; i < 23; ++i)  // 23: blocks of unequal size on 2 and 3 ranks
    text += std::to_string(-11.0 + i) + "," + std::to_string(0.37 * i - 4.0) + "," +
            std::to_string(0.6 + 0.03 * i) + "," + std::to_string(0.27 * i) + "\n";
  const auto dir = vantage::test::scratchDir("score-mpi");
  vantage::test::writeFile(dir / "c.csv", text);
  const std::string cands = "\"" + (dir / "c.csv").string() + "\"";
  const std::string flags = " score --map " + mapPath() + " --candidates " + cands + " --step 4 --threads 1";
  const auto one = runCli(flags + " --out \"" + (dir / "one.csv").string() + "\"", "score-mpi-one");
  REQUIRE(one.status == 0);
  const std::string launcher = std::string("\"") + VANTAGE_MPIEXEC + "\" --oversubscribe" +
                               (::geteuid() == 0 ? " --allow-run-as-root" : "");
  for (const int n : {2, 3}) {
    INFO(n << " ranks");
    const auto out = dir / ("ranks" + std::to_string(n) + ".csv");
    const std::string cmd = launcher + " -np " + std::to_string(n) + " \"" + VANTAGE_CLI_PATH + "\"" + flags +
                            " --out \"" + out.string() + "\" 2>\"" + (dir / "err.txt").string() + "\"";
    const int raw = std::system(cmd.c_str());
    INFO(vantage::test::readFile(dir / "err.txt"));
    REQUIRE(WIFEXITED(raw));
    REQUIRE(WEXITSTATUS(raw) == 0);
    CHECK(vantage::test::readFile(out) == vantage::test::readFile(dir / "one.csv"));
  }
  // A bad map: every rank names it, status 2, no output. The first rank to fail aborts the others,
  // so which rank's line is written is a race: either will do.
  const auto bad = dir / "bad.csv";
  const std::string cmd = launcher + " -np 2 \"" + VANTAGE_CLI_PATH + "\" score --map \"" +
                          (dir / "missing.bt").string() + "\" --candidates " + cands + " --out \"" + bad.string() +
                          "\" >/dev/null 2>\"" + (dir / "bad-err.txt").string() + "\"";
  const int raw = std::system(cmd.c_str());
  REQUIRE(WIFEXITED(raw));
  CHECK(WEXITSTATUS(raw) == 2);
  CHECK_THAT(vantage::test::readFile(dir / "bad-err.txt"),
             Catch::Contains("vantage: error: (rank ") && Catch::Contains(" of 2) cannot open map file"));
  CHECK_FALSE(std::filesystem::exists(bad));
  // Commands that do not share out their work refuse under 2 ranks instead of running twice.
  const std::string sim = launcher + " -np 2 \"" + VANTAGE_CLI_PATH + "\" simulate --scene car --max-scans 1 --out \"" +
                          (dir / "sim").string() + "\" >/dev/null 2>\"" + (dir / "sim-err.txt").string() + "\"";
  const int sim_raw = std::system(sim.c_str());
  REQUIRE(WIFEXITED(sim_raw));
  CHECK(WEXITSTATUS(sim_raw) == 2);
  CHECK_THAT(vantage::test::readFile(dir / "sim-err.txt"),
             Catch::Contains("runs as one process; only 'score' and 'experiments compare'"));
  CHECK_FALSE(std::filesystem::exists(dir / "sim"));
}
#endif
