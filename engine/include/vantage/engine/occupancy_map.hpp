// The occupancy map of the object's region of interest (paper Sec. III-B; SPEC §1 step 3): an
// OctoMap OcTree at 5 cm with OctoMap's default sensor model, the ROI applied as OctoMap's
// bounding-box limit, read from and written to `.bt` (compact) and `.ot` (full, log-odds kept).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vantage/kernels/geometry.hpp"

namespace octomap {
class OcTree;
}

namespace vantage {

/// OctoMap's sensor model. Defaults are OctoMap's own (OcTree constructor), as SPEC §1 step 3 fixes.
struct SensorModel {
  double prob_hit = 0.7;             ///< OctoMap default
  double prob_miss = 0.4;            ///< OctoMap default
  double clamping_min = 0.1192;      ///< OctoMap default
  double clamping_max = 0.971;       ///< OctoMap default
  double occupancy_threshold = 0.5;  ///< OctoMap default
};

/// Occupancy map over an octomap::OcTree. Unknown space is space without a node (P_o = 0.5).
/// \note Threading guarantees: const member functions may run concurrently; anything that modifies
/// the map (insertion, setRoi, load) must not overlap any other access.
/// Where a map update touched the tree: the 8³-voxel bricks of OctoMap keys it updated (what
/// insertSweep() and insertFreeCylinder() append when given one), so that Scorer::updateMap() rebuilds
/// only those. A brick is (k0 >> 3) | (k1 >> 3) << 13 | (k2 >> 3) << 26 of any key in it, with bit 63
/// set when a key of it was updated as occupied (a hit). Duplicates are allowed.
struct MapChanges {
  static constexpr std::uint64_t kHit = std::uint64_t{1} << 63;
  std::vector<std::uint64_t> bricks;
  void clear() noexcept { bricks.clear(); }
  [[nodiscard]] bool empty() const noexcept { return bricks.empty(); }
};

class OccupancyMap {
 public:
  /// An empty map. Throws vantage::InputError for a non-positive or non-finite resolution.
  explicit OccupancyMap(double resolution = 0.05, const SensorModel& model = {});
  ~OccupancyMap();
  OccupancyMap(OccupancyMap&&) noexcept;
  OccupancyMap& operator=(OccupancyMap&&) noexcept;
  OccupancyMap(const OccupancyMap& other);
  OccupancyMap& operator=(const OccupancyMap& other);

  /// Reads a `.bt` or `.ot` file (chosen by content, not extension). Throws vantage::FileError when
  /// the file cannot be opened and vantage::InputError when it is not a valid OcTree file: another
  /// tree type, a header without id/size/res/data, a resolution outside [0.1 mm, 1 km], nodes deeper
  /// than the tree's 16 levels, fewer or more nodes than the header says, or a non-finite log-odds.
  /// The file is checked before any node is made, so memory stays within a constant times its size;
  /// the tree is then read on `threads` threads (<= 0: all), node for node and value for value the one
  /// OctoMap's readBinary() or AbstractOcTree::read() makes of the file.
  [[nodiscard]] static OccupancyMap load(const std::string& path, int threads = 0);
  /// Writes `.bt` (compact: free/occupied only) or `.ot` (full: log-odds kept), by the path's
  /// extension. Throws vantage::InputError for another extension, vantage::FileError on failure.
  void save(const std::string& path) const;

  [[nodiscard]] double resolution() const noexcept;
  [[nodiscard]] SensorModel sensorModel() const noexcept;

  /// Region of interest: applied as OctoMap's bounding-box limit for insertion, and the default
  /// box for information gain. Throws vantage::InputError for an inverted or non-finite box.
  void setRoi(const Aabb& roi);
  void clearRoi();
  [[nodiscard]] std::optional<Aabb> roi() const noexcept;

  /// Occupancy probability of the voxel containing p; 0.5 when it has no node (unknown).
  [[nodiscard]] double probability(const Eigen::Vector3d& p) const;
  /// True when the voxel containing p has a node (has been observed).
  [[nodiscard]] bool isKnown(const Eigen::Vector3d& p) const;

  /// Bounding box of all nodes of the tree (OctoMap's metric min/max); nullopt for an empty map.
  [[nodiscard]] std::optional<Aabb> knownBounds() const;
  [[nodiscard]] std::size_t leafCount() const;
  [[nodiscard]] std::size_t occupiedLeafCount() const;
  [[nodiscard]] bool empty() const;

  /// The underlying OcTree, for Vantage's own kernels and for embedders that need OctoMap itself.
  [[nodiscard]] octomap::OcTree& tree() noexcept { return *tree_; }
  [[nodiscard]] const octomap::OcTree& tree() const noexcept { return *tree_; }

 private:
  friend class MapFile;
  explicit OccupancyMap(std::unique_ptr<octomap::OcTree> tree);
  std::unique_ptr<octomap::OcTree> tree_;
  std::optional<Aabb> roi_;
};

}  // namespace vantage
