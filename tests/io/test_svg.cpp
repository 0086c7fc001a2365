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

TEST_CASE("line chart draws dashed series, a note and whole-number ticks for whole-number x", "[unit]") {
  const auto svg = lineChartSvg("Coverage", "scan", "c_p (%)",
                                {{"nbv", categoricalColour(0), {{1, 10}, {2, 40}, {3, 55}}},
                                 {"circle8", categoricalColour(1), {{1, 12}, {2, 30}}, "6 4"}},
                                0, 100, "mean over seeds 1, 2");
  std::size_t polylines = 0;
  for (std::size_t p = svg.find("<polyline"); p != std::string::npos; p = svg.find("<polyline", p + 1))
    ++polylines;
  CHECK(polylines == 2);
  // The dash on the curve and on its legend line only.
  std::size_t dashes = 0;
  for (std::size_t p = svg.find("stroke-dasharray=\"6 4\""); p != std::string::npos;
       p = svg.find("stroke-dasharray=\"6 4\"", p + 1))
    ++dashes;
  CHECK(dashes == 2);
  CHECK_THAT(svg, Catch::Contains(">mean over seeds 1, 2</text>"));
  CHECK_THAT(svg, Catch::Contains(">2</text>"));
  CHECK_THAT(svg, !Catch::Contains(">1.5</text>"));  // no tick between scans 1 and 2
  // The palette's first colours differ from each other.
  for (std::size_t i = 0; i < 8; ++i)
    for (std::size_t j = i + 1; j < 8; ++j) CHECK(categoricalColour(i) != categoricalColour(j));
  CHECK(categoricalColour(8) == categoricalColour(0));
}
