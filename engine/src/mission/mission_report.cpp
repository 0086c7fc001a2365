// Mission report files: metrics, per-scan table, walked path, pictures, one HTML page.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "vantage/engine/mission_result.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/io/candidates_csv.hpp"
#include "vantage/io/svg.hpp"
#include "vantage/kernels/error.hpp"

namespace vantage {
namespace {

namespace fs = std::filesystem;
using io::formatRoundTrip;

void writeText(const fs::path& path, const std::string& text) {
  io::writeFileAtomically(path.string(), text);
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string scansCsv(const MissionResult& r) {
  std::ostringstream o;
  o << "scan,x,y,yaw,coverage,returns,processed,object_voxels,surface_cells,new_surface_cells,"
       "candidates,u_best,gain,position_cost,traversal_cost,next_x,next_y,next_yaw,path_length,"
       "transit,goal_x,goal_y,rule_held,spread,stalled,stall_view,t_nbv,t_planning\n";
  for (const auto& s : r.scans) {
    o << s.index << ',' << formatRoundTrip(s.pose.x) << ',' << formatRoundTrip(s.pose.y) << ','
      << formatRoundTrip(s.pose.yaw) << ',' << formatRoundTrip(s.coverage) << ',' << s.returns << ','
      << s.processed << ',' << s.object_voxels << ',' << s.surface_cells << ',' << s.new_surface_cells << ',';
    if (s.decided) {
      o << s.candidates << ',' << formatRoundTrip(s.u_best) << ',' << formatRoundTrip(s.gain) << ','
        << formatRoundTrip(s.position_cost) << ',' << formatRoundTrip(s.traversal_cost) << ','
        << formatRoundTrip(s.next.x) << ',' << formatRoundTrip(s.next.y) << ',' << formatRoundTrip(s.next.yaw)
        << ',' << formatRoundTrip(s.path_length) << ',' << (s.transit ? 1 : 0) << ',';
      if (s.transit)
        o << formatRoundTrip(s.far_goal.x) << ',' << formatRoundTrip(s.far_goal.y);
      else
        o << ',';
      o << ',' << (s.rule_held ? 1 : 0) << ',' << (s.spread ? 1 : 0) << ',' << (s.stalled ? 1 : 0) << ','
        << (s.stall_view ? 1 : 0);
      o << ',' << formatRoundTrip(s.t_nbv_s) << ',' << formatRoundTrip(s.t_planning_s) << '\n';
    } else {
      o << ",,,,,,,,,,,,,,,,,\n";
    }
  }
  return o.str();
}

std::string pathCsv(const MissionResult& r) {
  std::ostringstream o;
  o << "index,x,y,yaw\n";
  for (std::size_t i = 0; i < r.path.size(); ++i)
    o << i << ',' << formatRoundTrip(r.path[i].x) << ',' << formatRoundTrip(r.path[i].y) << ','
      << formatRoundTrip(r.path[i].yaw) << '\n';
  return o.str();
}

// ASCII PLY polyline: one vertex per path state and one edge per step, so viewers draw the walked
// path. The path is planar (SE(2) states), so z is 0.
std::string pathPly(const MissionResult& r) {
  std::ostringstream o;
  o << "ply\nformat ascii 1.0\ncomment Vantage walked path (map frame, metres)\nelement vertex "
    << r.path.size() << "\nproperty double x\nproperty double y\nproperty double z\nelement edge "
    << (r.path.empty() ? 0 : r.path.size() - 1)
    << "\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  for (const auto& p : r.path) o << formatRoundTrip(p.x) << ' ' << formatRoundTrip(p.y) << " 0\n";
  for (std::size_t i = 1; i < r.path.size(); ++i) o << i - 1 << ' ' << i << '\n';
  return o.str();
}

// Colours and pixel sizes of the top-down picture.
const char* const kObjectGrey = "#555555";
const char* const kRoiRed = "#d62728";
const char* const kPathOrange = "#ff7f0e";
const char* const kStartGreen = "#2ca02c";
constexpr double kCandidatePx = 2.5;  // radius of a candidate dot
constexpr double kScanPx = 4.5;       // radius of a scan marker

Aabb pictureBounds(const MissionResult& r) {
  Aabb b = r.roi;
  auto grow = [&](double x, double y) {
    b.min.x() = std::min(b.min.x(), x);
    b.min.y() = std::min(b.min.y(), y);
    b.max.x() = std::max(b.max.x(), x);
    b.max.y() = std::max(b.max.y(), y);
  };
  for (const auto& p : r.path) grow(p.x, p.y);
  for (const auto& c : r.last_candidates) grow(c.pose.x, c.pose.y);
  return b.inflated(1.5);
}

// Top-down picture (paper Fig. 4). Layers from the bottom: elevation and traversability, the object's
// outline, the ROI, the last decision's candidates, the scan markers, the walked path over them and the
// scan numbers over everything, each on a halo and kept off the markers and off each other (labels that
// find no free spot are left out: scans.csv and the report's table list every scan). Markers, lines
// and text have fixed pixel sizes, so that a long mission over a large site stays legible; a title
// strip above the map and a legend strip below it keep both off the map.
std::string topDownSvg(const MissionResult& r) {
  const int width_px = 900;
  const double title_px = 30.0, legend_px = 60.0;
  Aabb view = pictureBounds(r);
  const double m_per_px = std::max(1e-9, view.max.x() - view.min.x()) / width_px;
  view.max.y() += title_px * m_per_px;
  view.min.y() -= legend_px * m_per_px;
  io::SvgDocument doc(view, width_px);
  const double W = doc.widthPx(), H = doc.heightPx();
  auto mx = [&](double px) { return view.min.x() + px * m_per_px; };  // picture pixels to metres
  auto my = [&](double py) { return view.max.y() - py * m_per_px; };
  auto px = [&](double x) { return (x - view.min.x()) / m_per_px; };  // metres to picture pixels
  auto py = [&](double y) { return (view.max.y() - y) / m_per_px; };

  const TerrainLayer& t = r.terrain;
  if (t.nx > 0 && t.ny > 0 &&
      t.height.size() == static_cast<std::size_t>(t.nx) * static_cast<std::size_t>(t.ny)) {
    float lo = INFINITY, hi = -INFINITY;
    for (float h : t.height)
      if (std::isfinite(h)) lo = std::min(lo, h), hi = std::max(hi, h);
    io::RgbImage img(t.nx, t.ny, 235);
    for (int j = 0; j < t.ny; ++j)
      for (int i = 0; i < t.nx; ++i) {
        const std::size_t k =
            static_cast<std::size_t>(j) * static_cast<std::size_t>(t.nx) + static_cast<std::size_t>(i);
        const int row = t.ny - 1 - j;  // image row 0 is the top (largest y)
        if (!std::isfinite(t.height[k])) continue;
        std::uint8_t cr, cg, cb;
        io::viridisRgb(hi > lo ? (t.height[k] - lo) / (hi - lo) : 0.5, cr, cg, cb);
        if (!t.state.empty() && t.state[k] == 2) {  // unsafe: tint red
          cr = static_cast<std::uint8_t>(std::min(255, cr / 2 + 128));
          cg = static_cast<std::uint8_t>(cg / 3);
          cb = static_cast<std::uint8_t>(cb / 3);
        }
        img.set(i, row, cr, cg, cb);
      }
    doc.image(t.x0, t.y0, t.x0 + t.nx * t.cell, t.y0 + t.ny * t.cell, img, 0.9);
  }
  // Object outline: its triangles projected on the ground, outlined so that walls (whose faces project
  // to lines) show too.
  for (const auto& tri : r.object.triangles) {
    std::vector<std::pair<double, double>> pts;
    for (int c = 0; c < 3; ++c) {
      const auto& v = r.object.vertices[static_cast<std::size_t>(tri[c])];
      pts.emplace_back(v.x(), v.y());
    }
    doc.polyline(pts, kObjectGrey, 0.8 * m_per_px, true, kObjectGrey);
  }
  doc.rect(r.roi.min.x(), r.roi.min.y(), r.roi.max.x(), r.roi.max.y(), "none", kRoiRed, 1.5 * m_per_px);
  double u_max = 0.0;
  for (const auto& c : r.last_candidates) u_max = std::max(u_max, c.utility);
  for (const auto& c : r.last_candidates)
    doc.circle(c.pose.x, c.pose.y, kCandidatePx * m_per_px, io::viridis(u_max > 0 ? c.utility / u_max : 0));

  // Scan markers, the path over them, then the numbers, kept off the markers, the strips and each other.
  doc.reserve({0.0, 0.0, W, title_px});
  doc.reserve({0.0, H - legend_px, W, H});
  for (const auto& s : r.scans) {
    const bool first = &s == &r.scans.front();
    doc.circle(s.pose.x, s.pose.y, kScanPx * m_per_px, first ? kStartGreen : "#ffffff", "#222222",
               1.2 * m_per_px);
    const double cx = px(s.pose.x), cy = py(s.pose.y), e = kScanPx + 1.0;
    doc.reserve({cx - e, cy - e, cx + e, cy + e});
  }
  std::vector<std::pair<double, double>> walked;
  for (const auto& p : r.path) walked.emplace_back(p.x, p.y);
  doc.polyline(walked, kPathOrange, 2.0 * m_per_px);
  std::size_t labelled = 0;
  if (!r.scans.empty()) {
    // First and last scans first (always labelled), then the others in order.
    std::vector<std::size_t> order{0};
    if (r.scans.size() > 1) order.push_back(r.scans.size() - 1);
    for (std::size_t i = 1; i + 1 < r.scans.size(); ++i) order.push_back(i);
    for (std::size_t k = 0; k < order.size(); ++k) {
      const auto& s = r.scans[order[k]];
      labelled += doc.label(s.pose.x, s.pose.y, std::to_string(s.index), 11.0, kScanPx + 1.5, k < 2) ? 1 : 0;
    }
  }

  // The strips are white over whatever of the elevation raster reaches into them.
  doc.rect(mx(0), my(0), mx(W), my(title_px), "#ffffff");
  doc.rect(mx(0), my(H - legend_px), mx(W), my(H), "#ffffff");
  std::string title = r.scene + " / " + r.gain + " / " + r.planner + ": top-down view after " +
                      std::to_string(r.scans.size()) + (r.scans.size() == 1 ? " scan" : " scans") + ", " +
                      fixed(r.distance_m, 1) + " m walked";
  if (labelled < r.scans.size())
    title += " (" + std::to_string(labelled) + " scans numbered, the others would overlap)";
  doc.caption(10, 20, title, 14);

  // Legend: two rows of swatches in the bottom strip.
  const double row1 = H - legend_px + 20, row2 = H - legend_px + 44;
  doc.polyline({{mx(12), my(row1 - 4)}, {mx(36), my(row1 - 4)}}, kPathOrange, 2.0 * m_per_px);
  doc.caption(42, row1, "path walked", 12);
  doc.circle(mx(160), my(row1 - 4), kScanPx * m_per_px, kStartGreen, "#222222", 1.2 * m_per_px);
  doc.circle(mx(176), my(row1 - 4), kScanPx * m_per_px, "#ffffff", "#222222", 1.2 * m_per_px);
  doc.caption(188, row1, "scans, numbered (green: the first)", 12);
  doc.rect(mx(440), my(row1), mx(456), my(row1 - 10), kObjectGrey);
  doc.caption(462, row1, "object (projected)", 12);
  doc.rect(mx(600), my(row1), mx(616), my(row1 - 10), "none", kRoiRed, 1.5 * m_per_px);
  doc.caption(622, row1, "region of interest", 12);
  for (int i = 0; i < 5; ++i)
    doc.circle(mx(14 + 9 * i), my(row2 - 4), kCandidatePx * m_per_px, io::viridis(i / 4.0));
  doc.caption(60, row2, "last candidates, utility low to high", 12);
  for (int i = 0; i < 8; ++i)
    doc.rect(mx(440 + 5 * i), my(row2), mx(445 + 5 * i), my(row2 - 10), io::viridis(i / 7.0));
  doc.rect(mx(486), my(row2), mx(496), my(row2 - 10), "#c02a2a");
  doc.caption(502, row2, "elevation low to high; unsafe (red tint)", 12);
  return doc.str();
}

std::string coverageSvg(const MissionResult& r) {
  io::ChartSeries s{r.gain + " (" + r.planner + ")", "#1f77b4", {}};
  for (const auto& scan : r.scans)
    if (std::isfinite(scan.coverage)) s.points.emplace_back(scan.index, 100.0 * scan.coverage);
  return io::lineChartSvg("Coverage of " + r.scene + " against scans", "scan", "coverage c_p (%)", {s}, 0.0,
                          100.0);
}

std::string reportHtml(const MissionResult& r) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>Vantage mission: "
    << io::xmlEscape(r.scene)
    << "</"
       "title>\n<style>body{font-family:sans-serif;margin:2em;max-width:1000px}table{border-collapse:"
       "collapse}"
       "td,th{border:1px solid #ccc;padding:3px "
       "8px;text-align:right}th{background:#f4f4f4}</style></head><body>\n"
    << "<h1>Active mapping mission: " << io::xmlEscape(r.scene) << "</h1>\n"
    << "<p>Information gain <b>" << io::xmlEscape(r.gain) << "</b>, planner <b>" << io::xmlEscape(r.planner)
    << "</b>, seed " << r.seed << ", "
    << (r.threads > 0 ? std::to_string(r.threads) + (r.threads == 1 ? " thread" : " threads")
                      : std::string("all hardware threads"))
    << "; ended by <b>" << io::xmlEscape(r.terminated_by) << "</b>.</p>\n"
    << (r.collisions > 0
            ? "<p style=\"color:#b00\"><b>Collision: " + std::to_string(r.collisions) + " of " +
                  std::to_string(r.path_states) + " walked states touch the scene</b> (min clearance " +
                  fixed(r.min_clearance_m, 3) + " m).</p>\n"
            : "<p>No collision: the smallest clearance of the body along the walked path is " +
                  fixed(r.min_clearance_m, 3) + " m (" + std::to_string(r.path_states) +
                  " states checked).</p>\n")
    << (std::isfinite(r.ground_bound)
            ? "<p>Ground-visible bound B (the share of the surface some standing pose sees at all): " +
                  fixed(100.0 * r.ground_bound, 2) + " %; normalised coverage c<sub>p</sub> / B: <b>" +
                  fixed(r.ground_bound > 0.0 ? 100.0 * r.coverage / r.ground_bound : 0.0, 2) + " %</b>.</p>\n"
            : std::string())
    << "<table><tr><th>c<sub>p</sub> %</th><th>d<sub>t</sub> m</th><th>n<sub>s</sub></th>"
       "<th>t<sub>all</sub></th><th>t<sub>nbv</sub> "
       "s</th><th>rays/candidate</th><th>candidates</th></tr>\n<tr><td>"
    << fixed(100.0 * r.coverage, 2) << "</td><td>" << fixed(r.distance_m, 2) << "</td><td>" << r.scans.size()
    << "</td><td>" << formatMinutesSeconds(r.t_all_s) << "</td><td>" << fixed(r.t_nbv_s, 3) << "</td><td>"
    << r.rays_per_candidate << "</td><td>" << r.candidates << "</td></tr></table>\n"
    << "<h2>Coverage against scans</h2>\n<img src=\"coverage.svg\" alt=\"coverage against scan number\">\n"
    << "<h2>Top-down view</h2>\n<img src=\"topdown.svg\" alt=\"top-down view\" style=\"max-width:100%\">\n"
    << "<h2>Scans</h2>\n<table><tr><th>scan</th><th>x</th><th>y</th><th>yaw</th><th>c<sub>p</sub> %</th>"
       "<th>U<sub>best</sub></th><th>G</th><th>P</th><th>T</th><th>path m</th><th>t<sub>nbv</sub> "
       "s</th><th>view</th></tr>\n";
  for (const auto& s : r.scans) {
    o << "<tr><td>" << s.index << "</td><td>" << fixed(s.pose.x, 2) << "</td><td>" << fixed(s.pose.y, 2)
      << "</td><td>" << fixed(s.pose.yaw, 2) << "</td><td>" << fixed(100.0 * s.coverage, 2) << "</td>";
    if (s.decided)
      o << "<td>" << fixed(s.u_best, 1) << "</td><td>" << fixed(s.gain, 1) << "</td><td>"
        << fixed(s.position_cost, 2) << "</td><td>" << fixed(s.traversal_cost, 2) << "</td><td>"
        << fixed(s.path_length, 2) << "</td><td>" << fixed(s.t_nbv_s, 3) << "</td><td>"
        << (s.spread    ? "spread"
            : s.transit ? "transit"
                        : "utility")
        << (s.stall_view ? ", stalled, viewed"
            : s.stalled  ? ", stalled"
                         : "")
        << (s.rule_held ? ", rule held" : "") << "</td>";
    else
      o << "<td colspan=\"7\">—</td>";
    o << "</tr>\n";
  }
  o << "</table>\n<p>Files: <a href=\"metrics.json\">metrics.json</a>, <a href=\"scans.csv\">scans.csv</a>, "
       "<a href=\"path.csv\">path.csv</a>, <a href=\"path.ply\">path.ply</a>, map.ot, map.bt, "
       "cloud.ply.</p>\n"
       "</body></html>\n";
  return o.str();
}

}  // namespace

std::string formatMinutesSeconds(double seconds) {
  const long s = std::lround(seconds);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02ld:%02ld", s / 60, s % 60);
  return buf;
}

std::string missionMetricsJson(const MissionResult& r) {
  nlohmann::ordered_json j;
  j["scene"] = r.scene;
  j["gain"] = r.gain;
  j["planner"] = r.planner;
  j["seed"] = r.seed;
  j["coverage"] = r.coverage;
  if (std::isfinite(r.ground_bound)) {
    j["ground_bound"] = r.ground_bound;
    j["normalised_coverage"] = r.ground_bound > 0.0 ? r.coverage / r.ground_bound : 0.0;
  } else {
    j["ground_bound"] = nullptr;
    j["normalised_coverage"] = nullptr;
  }
  j["distance_m"] = r.distance_m;
  j["scans"] = r.scans.size();
  j["terminated_by"] = r.terminated_by;
  j["collisions"] = r.collisions;
  j["min_clearance_m"] = r.min_clearance_m;
  j["path_states"] = r.path_states;
  j["rays_per_candidate"] = r.rays_per_candidate;
  j["frontier_far_m"] = r.frontier_far_m;
  j["candidates"] = r.candidates;
  j["t_all_s"] = r.t_all_s;
  j["t_compute_s"] = r.t_compute_s;
  j["t_nbv_s"] = r.t_nbv_s;
  j["t_planning_s"] = r.t_planning_s;
  nlohmann::ordered_json curve = nlohmann::ordered_json::array();
  for (const auto& s : r.scans) curve.push_back(s.coverage);
  j["coverage_per_scan"] = curve;
  return j.dump(2) + "\n";
}

void writeMissionReport(const MissionResult& r, const std::string& dir_name) {
  const fs::path dir(dir_name);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw FileError("cannot create output directory '" + dir_name + "': " + ec.message());
  writeText(dir / "metrics.json", missionMetricsJson(r));
  writeText(dir / "scans.csv", scansCsv(r));
  writeText(dir / "path.csv", pathCsv(r));
  writeText(dir / "path.ply", pathPly(r));
  writeText(dir / "coverage.svg", coverageSvg(r));
  writeText(dir / "topdown.svg", topDownSvg(r));
  writeText(dir / "report.html", reportHtml(r));
}

}  // namespace vantage
