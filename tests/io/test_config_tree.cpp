// ConfigTree: YAML flattened to dotted keys, typed reads, unknown keys, errors.
#include <catch2/catch.hpp>

#include "test_util.hpp"
#include "vantage/io/config_tree.hpp"
#include "vantage/kernels/error.hpp"

using vantage::io::ConfigTree;

TEST_CASE("nested YAML becomes dotted keys with typed reads", "[unit]") {
  const auto t = ConfigTree::fromString(
      "ig:\n  gain: rse\n  angular_step_deg: 2.5\n  unknown_band: [0.2, 0.8]\n"
      "mission:\n  seed: 7\n  clear: true\n");
  CHECK(t.getString("ig.gain") == "rse");
  CHECK(t.getDouble("ig.angular_step_deg") == 2.5);
  CHECK(t.getDoubles("ig.unknown_band") == std::vector<double>{0.2, 0.8});
  CHECK(t.getInt("mission.seed") == 7);
  CHECK(t.getBool("mission.clear"));
  CHECK(t.unknownKeys() == std::vector<std::string>{});
  const auto u = ConfigTree::fromString("a: 1\nb: 2\n");
  (void)u.getInt("a");
  CHECK(u.unknownKeys() == std::vector<std::string>{"b"});
  CHECK(ConfigTree::fromString("").keys().empty());
}

TEST_CASE("bad configuration text gives clear errors", "[unit]") {
  CHECK_THROWS_WITH(ConfigTree::fromString("a: [1, 2\n", "c.yaml"),
                    Catch::Contains("c.yaml: not valid YAML (line"));
  CHECK_THROWS_WITH(ConfigTree::fromString("- 1\n- 2\n", "c.yaml"),
                    Catch::Contains("must be a YAML mapping"));
  const auto t = ConfigTree::fromString("x: abc\ny: 1.5\nz: maybe\n", "c.yaml");
  CHECK_THROWS_WITH(t.getDouble("x"), Catch::Contains("'x' must be a finite number"));
  CHECK_THROWS_WITH(t.getInt("y"), Catch::Contains("'y' must be an integer"));
  CHECK_THROWS_WITH(t.getBool("z"), Catch::Contains("'z' must be true or false"));
  CHECK_THROWS_WITH(t.getDouble("missing"), Catch::Contains("missing key 'missing'"));
  CHECK_THROWS_AS(ConfigTree::fromFile("/nonexistent/c.yaml"), vantage::FileError);
}
