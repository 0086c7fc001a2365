// Pictures for mission reports: a small SVG builder over a metric (map-frame) view box with y up,
// PNG encoding of rasters (stb_image_write) to embed layers such as the elevation map, and a line
// chart for curves like coverage against scan number (paper Fig. 5).
#pragma once

#include <cstdint>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "vantage/kernels/geometry.hpp"

namespace vantage::io {

/// An RGB raster, row 0 at the top.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< 3 bytes per pixel, row-major
  RgbImage() = default;
  RgbImage(int w, int h, std::uint8_t fill = 255)
      : width(w), height(h), rgb(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3, fill) {}
  void set(int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    const std::size_t i =
        (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3;
    rgb[i] = r;
    rgb[i + 1] = g;
    rgb[i + 2] = b;
  }
};

/// PNG bytes of an image. Throws vantage::InputError for an empty image.
[[nodiscard]] std::string encodePng(const RgbImage& image);
/// Writes an image as PNG. Throws vantage::FileError on failure.
void writePng(const std::string& path, const RgbImage& image);
[[nodiscard]] std::string base64(const std::string& bytes);

/// "#rrggbb" of a value in [0, 1] on a perceptually ordered colour map (viridis).
[[nodiscard]] std::string viridis(double t);
void viridisRgb(double t, std::uint8_t& r, std::uint8_t& g, std::uint8_t& b);

/// A box in picture pixels (x right, y down), e.g. the box of a placed label.
struct PixelBox {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
  /// True when the interiors intersect (boxes that only touch do not overlap).
  [[nodiscard]] bool overlaps(const PixelBox& o) const noexcept {
    return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1;
  }
};

/// SVG document whose user space is a metric box of the map (x right, y up).
/// \note Threading guarantees: none; use one document per thread.
class SvgDocument {
 public:
  /// `view` is the metric area drawn; `width_px` the picture's width (height follows the aspect).
  SvgDocument(const Aabb& view, int width_px);

  void rect(double x0, double y0, double x1, double y1, const std::string& fill,
            const std::string& stroke = "none", double stroke_width_m = 0.0, double opacity = 1.0);
  void circle(double x, double y, double r, const std::string& fill, const std::string& stroke = "none",
              double stroke_width_m = 0.0);
  void polyline(const std::vector<std::pair<double, double>>& pts, const std::string& stroke, double width_m,
                bool closed = false, const std::string& fill = "none", const std::string& dash = "");
  void text(double x, double y, const std::string& s, double size_m, const std::string& fill = "#000");
  /// An embedded PNG covering the metric box [x0,x1] x [y0,y1] (row 0 of the image at y1).
  void image(double x0, double y0, double x1, double y1, const RgbImage& img, double opacity = 1.0);
  /// Text in pixel coordinates on top of the picture (titles, legends).
  void caption(double px, double py, const std::string& s, double size_px, const std::string& fill = "#000");

  /// Keeps labels placed later off this box of the picture (a marker, a legend).
  void reserve(const PixelBox& box);
  /// A text label for the metric point (x, y) on a white halo box, placed by a fixed greedy rule: the
  /// first of 16 spots round the point (8 directions starting north-east, clockwise, `gap_px` from it,
  /// then the same 8 three times farther, with a leader line) whose box lies inside the picture and
  /// overlaps no label placed before and no reserved box. When none is free it draws nothing and
  /// returns false, unless `force`: a forced label also tries 6 and 10 times farther, and then takes
  /// the first spot inside the picture (or the first spot) even though it overlaps.
  bool label(double x, double y, const std::string& s, double size_px, double gap_px, bool force = false);
  /// Boxes of the labels placed so far, in placement order.
  [[nodiscard]] const std::vector<PixelBox>& labelBoxes() const noexcept { return labels_; }
  /// The box a label of `s` at `size_px` occupies, halo included, centred on (cx, cy) in pixels.
  [[nodiscard]] static PixelBox labelBox(double cx, double cy, const std::string& s, double size_px);

  [[nodiscard]] double pixelsPerMetre() const noexcept { return scale_; }
  [[nodiscard]] int widthPx() const noexcept { return width_px_; }
  [[nodiscard]] int heightPx() const noexcept { return height_px_; }

  [[nodiscard]] std::string str() const;
  void write(const std::string& path) const;

 private:
  [[nodiscard]] double sx(double x) const;
  [[nodiscard]] double sy(double y) const;
  Aabb view_;
  double scale_ = 1.0;
  int width_px_ = 0, height_px_ = 0;
  std::ostringstream body_;
  std::vector<PixelBox> reserved_, labels_;
};

/// "#rrggbb" of the i-th colour of a qualitative palette for curves that must be told apart: Okabe and
/// Ito's eight colours, safe for the common colour-vision deficiencies, cycled for i >= 8.
[[nodiscard]] std::string categoricalColour(std::size_t i);

/// One curve of a line chart.
struct ChartSeries {
  std::string label;
  std::string colour;
  std::vector<std::pair<double, double>> points;
  std::string dash = {};  ///< SVG stroke-dasharray of the line, e.g. "6 3"; empty: solid
};

/// A line chart with axes, ticks, labels and a legend (on a white box, so curves under it stay
/// readable), as an SVG document string. One `<polyline>` per series. A non-empty `note` is a line of
/// small text under the chart (how the curves were made, e.g. "mean over 5 seeds").
[[nodiscard]] std::string lineChartSvg(const std::string& title, const std::string& x_label,
                                       const std::string& y_label, const std::vector<ChartSeries>& series,
                                       double y_min, double y_max, const std::string& note = "");

/// Escapes text for XML/HTML.
[[nodiscard]] std::string xmlEscape(const std::string& s);

}  // namespace vantage::io
