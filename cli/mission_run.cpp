// One simulated mission with its report folder, shared by `vantage simulate` and `vantage experiments`.
#include "mission_run.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "vantage/engine/simulation.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/io/point_cloud_io.hpp"
#include "vantage/kernels/error.hpp"

namespace vantage::cli {
namespace {

namespace fs = std::filesystem;

void printScan(const ScanRecord& s, const MissionStep& step, std::size_t rays) {
  std::ostringstream o;
  o << "scan " << (s.index < 10 ? " " : "") << s.index << "  coverage " << fmt("%6.2f", 100.0 * s.coverage)
    << " %";
  if (s.decided)
    o << "  U_best " << fmt("%10.1f", s.u_best) << "  candidates " << s.candidates << "  t_nbv "
      << fmt("%.3f", s.t_nbv_s) << " s (" << rays << " rays/candidate)  path " << fmt("%.2f", s.path_length)
      << " m" << (s.transit ? "  transit" : "")
      << (s.stall_view ? "  stalled, viewed"
          : s.stalled  ? "  stalled"
                       : "")
      << (s.spread      ? "  spread"
          : s.rule_held ? "  rule held"
                        : "");
  if (step.done()) o << "  -> " << outcomeName(step.outcome);
  std::cout << o.str() << std::endl;
}

}  // namespace

const CLI::Validator kNonNegative(
    [](std::string& text) {
      return !text.empty() && text[0] != '-' ? std::string()
                                             : std::string("must be a non-negative integer, got ") + text;
    },
    "INT>=0");

std::string fmt(const char* format, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, value);
  return buf;
}

namespace {

MissionResult runAndWrite(const Scene& scene, const MissionConfig& c, const std::string& dir, bool verbose,
                          const volatile std::sig_atomic_t* interrupted, const std::string* scene_source,
                          const SimulationCheckpoint* resume, double ground_bound) {
  SimulatedMission sim(scene, c.mission, c.lidar);
  const std::size_t rays = sim.mission().raysPerCandidate();
  const fs::path d(dir);
  CheckpointCallback on_checkpoint;
  std::string configuration;
  if (scene_source) {
    std::error_code ec;
    fs::create_directories(d, ec);
    if (ec) throw FileError("cannot create the output directory " + dir + ": " + ec.message());
    configuration = describeMissionConfig(c);
    on_checkpoint = [&](const SimulationCheckpoint& cp) {
      SimulationCheckpoint named = cp;
      named.scene = *scene_source;
      named.configuration = configuration;
      io::writeFileAtomically((d / kCheckpointFile).string(), checkpointJson(named));
    };
  }
  MissionResult r = sim.run(
      [&](const ScanRecord& s, const MissionStep& step) {
        if (verbose) printScan(s, step, rays);
        if (interrupted && *interrupted) sim.requestStop();
      },
      on_checkpoint, resume);
  r.ground_bound = ground_bound;
  writeMissionReport(r, dir);
  sim.mission().map().save((d / "map.ot").string());
  sim.mission().map().save((d / "map.bt").string());
  io::writePly((d / "cloud.ply").string(), sim.mission().cloud());
  io::writeFileAtomically((d / "config.yaml").string(), describeMissionConfig(c));
  return r;
}

}  // namespace

MissionResult runOne(const Scene& scene, const MissionConfig& c, const std::string& dir, bool verbose,
                     const volatile std::sig_atomic_t* interrupted, double ground_bound) {
  return runAndWrite(scene, c, dir, verbose, interrupted, nullptr, nullptr, ground_bound);
}

MissionResult runCheckpointed(const Scene& scene, const std::string& scene_source, const MissionConfig& config,
                              const std::string& dir, bool verbose, const volatile std::sig_atomic_t* interrupted,
                              const SimulationCheckpoint* resume, double ground_bound) {
  return runAndWrite(scene, config, dir, verbose, interrupted, &scene_source, resume, ground_bound);
}

}  // namespace vantage::cli
