// Report pictures: base64, PNG encoding, SVG coordinates, charts.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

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

TEST_CASE("labels take the first free spot round their point and never overlap", "[unit]") {
  SvgDocument doc({{0, 0, 0}, {10, 10, 0}}, 200);  // 20 px per metre
  const PixelBox unit = SvgDocument::labelBox(0, 0, "7", 10);
  const double hw = 0.5 * (unit.x1 - unit.x0), hh = 0.5 * (unit.y1 - unit.y0);
  CHECK(hw == Approx(0.5 * (0.64 * 10 + 4)));
  CHECK(hh == Approx(7.0));
  // Alone, a label goes north-east of its point (100, 100 px), `gap` away along the diagonal.
  REQUIRE(doc.label(5, 5, "7", 10, 5));
  const PixelBox ne = doc.labelBoxes().back();
  CHECK(ne.x0 == Approx(100 + 5 * 0.7071));
  CHECK(ne.y1 == Approx(100 - 5 * 0.7071));
  // The next label for the same point cannot overlap it; east would, so it goes south-east.
  REQUIRE(doc.label(5, 5, "8", 10, 5));
  CHECK(doc.labelBoxes().back().x0 == Approx(100 + 5 * 0.7071));
  CHECK(doc.labelBoxes().back().y0 == Approx(100 + 5 * 0.7071));
  // A reserved box is avoided too: east and south overlap those two, south-west is reserved, so the
  // third goes west.
  doc.reserve({80, 108, 97, 130});
  REQUIRE(doc.label(5, 5, "9", 10, 5));
  CHECK(doc.labelBoxes().back().x1 == Approx(95));
  CHECK(doc.labelBoxes().back().y0 == Approx(100 - hh));
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = i + 1; j < 3; ++j) CHECK_FALSE(doc.labelBoxes()[i].overlaps(doc.labelBoxes()[j]));
  // Near a corner of the picture the label stays inside it.
  REQUIRE(doc.label(9.95, 9.95, "10", 10, 5));
  const PixelBox c = doc.labelBoxes().back();
  CHECK(c.x0 >= 0);
  CHECK(c.y0 >= 0);
  CHECK(c.x1 <= 200);
  CHECK(c.y1 <= 200);
}

TEST_CASE("crowded labels: the placed ones are disjoint, the rest are left out unless forced", "[property]") {
  auto build = [](SvgDocument& doc, std::vector<bool>& placed) {
    doc.reserve({0, 0, 200, 20});  // a title strip
    for (int i = 0; i < 80; ++i) {
      const double a = 0.9 * i, r = 0.01 * i;
      placed.push_back(
          doc.label(5 + r * std::cos(a), 5 + r * std::sin(a), std::to_string(i + 1), 10, 5, i == 79));
    }
  };
  SvgDocument doc({{0, 0, 0}, {10, 10, 0}}, 200);
  std::vector<bool> placed;
  build(doc, placed);
  const auto& boxes = doc.labelBoxes();
  CHECK(boxes.size() == static_cast<std::size_t>(std::count(placed.begin(), placed.end(), true)));
  CHECK(boxes.size() > 8);
  CHECK(boxes.size() < 80);
  CHECK(placed.back());                                 // forced
  for (std::size_t i = 0; i + 1 < boxes.size(); ++i) {  // the forced last one may overlap
    CHECK_FALSE(boxes[i].overlaps({0, 0, 200, 20}));
    for (std::size_t j = i + 1; j + 1 < boxes.size(); ++j) CHECK_FALSE(boxes[i].overlaps(boxes[j]));
  }
  // Deterministic: the same calls draw the same picture.
  SvgDocument again({{0, 0, 0}, {10, 10, 0}}, 200);
  std::vector<bool> placed_again;
  build(again, placed_again);
  CHECK(again.str() == doc.str());
  CHECK(placed_again == placed);
}
