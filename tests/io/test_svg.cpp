// Report pictures: base64, PNG encoding, SVG coordinates, charts.
#include <catch2/catch.hpp>

#include "vantage/io/svg.hpp"
#include "vantage/kernels/error.hpp"

using namespace vantage::io;

TEST_CASE("base64 matches RFC 4648 test vectors", "[unit]") {
  CHECK(base64("") == "");
  CHECK(base64("f") == "Zg==");
  CHECK(base64("fo") == "Zm8=");
  CHECK(base64("foo") == "Zm9v");
  CHECK(base64("foobar") == "Zm9vYmFy");
}

TEST_CASE("PNG encoding produces a PNG signature and rejects empty images", "[unit]") {
  RgbImage img(4, 3, 0);
  img.set(1, 1, 255, 0, 0);
  const std::string png = encodePng(img);
  REQUIRE(png.size() > 8);
  CHECK(png.substr(1, 3) == "PNG");
  CHECK_THROWS_AS(encodePng(RgbImage{}), vantage::InputError);
}

TEST_CASE("SVG maps metric coordinates with y up", "[unit]") {
  SvgDocument doc({{0, 0, 0}, {10, 5, 0}}, 200);  // 20 px per metre
  doc.circle(10, 5, 1, "#f00");
  const std::string s = doc.str();
  CHECK_THAT(s, Catch::Contains("height=\"100\""));
  CHECK_THAT(s, Catch::Contains("cx=\"200.00\" cy=\"0.00\" r=\"20.00\""));
  CHECK(viridis(0.0) == "#440154");
  CHECK(viridis(1.0) == "#fde725");
}

TEST_CASE("line chart holds its title, labels and every point", "[unit]") {
  const auto svg =
      lineChartSvg("Coverage", "scan", "c_p (%)", {{"OA", "#1f77b4", {{1, 10}, {2, 40}, {3, 55}}}}, 0, 100);
  CHECK_THAT(svg, Catch::Contains("Coverage"));
  CHECK_THAT(svg, Catch::Contains("c_p (%)"));
  std::size_t circles = 0;
  for (std::size_t p = svg.find("<circle"); p != std::string::npos; p = svg.find("<circle", p + 1)) ++circles;
  CHECK(circles == 3);
}
