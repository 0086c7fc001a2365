// docs/EMBEDDING.md, first program: load an occupancy map and score scan candidates on it.
#include <vantage/vantage.hpp>

#include <cstdio>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: score_map MAP.bt\n");
    return 2;
  }
  try {
    const vantage::OccupancyMap map = vantage::OccupancyMap::load(argv[1]);
    vantage::ScoreOptions options;  // the defaults of `vantage score`
    options.gain = vantage::GainKind::RearSideEntropy;
    options.rays.angular_step_deg = 2.0;
    vantage::Scorer scorer(options);
    scorer.setMap(map);  // builds the scorer's own scene: the map may change or go away now

    std::vector<vantage::CandidateView> candidates;  // sensor origin (m) and heading (rad)
    for (int i = 0; i < 8; ++i) candidates.push_back({Eigen::Vector3d(-4.0 + 4.0 * i, 2.0, 1.0), 0.0});
    const std::vector<vantage::CandidateScore> scores = scorer.score(candidates);  // in input order
    for (std::size_t i = 0; i < scores.size(); ++i)
      std::printf("x %5.1f m: gain %5.1f over %zu rays\n", candidates[i].origin.x(), scores[i].gain,
                  scores[i].rays);
    return 0;
  } catch (const vantage::FileError& e) {  // the map cannot be read
    std::fprintf(stderr, "score_map: %s\n", e.what());
  } catch (const vantage::InputError& e) {  // not an octree, or invalid options
    std::fprintf(stderr, "score_map: %s\n", e.what());
  }
  return 1;
}
