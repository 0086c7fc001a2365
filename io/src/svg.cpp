// SVG builder, PNG encoding and line charts for mission reports.
#include "vantage/io/svg.hpp"

#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#endif
#include <stb/stb_image_write.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "vantage/io/atomic_file.hpp"
#include "vantage/kernels/error.hpp"

namespace vantage::io {
namespace {

void appendBytes(void* ctx, void* data, int size) {
  static_cast<std::string*>(ctx)->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string px(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

void writeText(const std::string& path, const std::string& text) {
  writeFileAtomically(path, text);
}

// "Nice" tick step for a span (1, 2 or 5 times a power of ten).
double tickStep(double span, int target) {
  const double raw = span / std::max(1, target);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

}  // namespace

std::string encodePng(const RgbImage& image) {
  if (image.width <= 0 || image.height <= 0) throw InputError("cannot encode an empty image");
  std::string out;
  if (!stbi_write_png_to_func(appendBytes, &out, image.width, image.height, 3, image.rgb.data(),
                              image.width * 3))
    throw InputError("PNG encoding failed");
  return out;
}

void writePng(const std::string& path, const RgbImage& image) {
  writeText(path, encodePng(image));
}

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += table[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += (i + 1 < bytes.size()) ? table[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

void viridisRgb(double t, std::uint8_t& r, std::uint8_t& g, std::uint8_t& b) {
  // Nine control points of matplotlib's viridis, linearly interpolated.
  static const std::array<std::array<double, 3>, 9> k = {{{68, 1, 84},
                                                          {71, 44, 122},
                                                          {59, 81, 139},
                                                          {44, 113, 142},
                                                          {33, 144, 141},
                                                          {39, 173, 129},
                                                          {92, 200, 99},
                                                          {170, 220, 50},
                                                          {253, 231, 37}}};
  if (!std::isfinite(t)) t = 0.0;
  t = std::clamp(t, 0.0, 1.0) * 8.0;
  const int i = std::min(7, static_cast<int>(t));
  const double f = t - i;
  auto mix = [&](int c) {
    return static_cast<std::uint8_t>(std::lround(k[i][c] + f * (k[i + 1][c] - k[i][c])));
  };
  r = mix(0);
  g = mix(1);
  b = mix(2);
}

std::string viridis(double t) {
  std::uint8_t r, g, b;
  viridisRgb(t, r, g, b);
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", r, g, b);
  return buf;
}

std::string xmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

SvgDocument::SvgDocument(const Aabb& view, int width_px) : view_(view), width_px_(width_px) {
  const double w = std::max(1e-9, view.max.x() - view.min.x());
  const double h = std::max(1e-9, view.max.y() - view.min.y());
  scale_ = width_px / w;
  height_px_ = static_cast<int>(std::ceil(h * scale_));
}

double SvgDocument::sx(double x) const {
  return (x - view_.min.x()) * scale_;
}
double SvgDocument::sy(double y) const {
  return (view_.max.y() - y) * scale_;
}

void SvgDocument::rect(double x0, double y0, double x1, double y1, const std::string& fill,
                       const std::string& stroke, double stroke_width_m, double opacity) {
  body_ << "<rect x=\"" << px(sx(std::min(x0, x1))) << "\" y=\"" << px(sy(std::max(y0, y1))) << "\" width=\""
        << px(std::abs(x1 - x0) * scale_) << "\" height=\"" << px(std::abs(y1 - y0) * scale_) << "\" fill=\""
        << fill << "\" stroke=\"" << stroke << "\" stroke-width=\"" << px(stroke_width_m * scale_)
        << "\" opacity=\"" << num(opacity) << "\"/>\n";
}

void SvgDocument::circle(double x, double y, double r, const std::string& fill, const std::string& stroke,
                         double stroke_width_m) {
  body_ << "<circle cx=\"" << px(sx(x)) << "\" cy=\"" << px(sy(y)) << "\" r=\"" << px(r * scale_)
        << "\" fill=\"" << fill << "\" stroke=\"" << stroke << "\" stroke-width=\""
        << px(stroke_width_m * scale_) << "\"/>\n";
}

void SvgDocument::polyline(const std::vector<std::pair<double, double>>& pts, const std::string& stroke,
                           double width_m, bool closed, const std::string& fill, const std::string& dash) {
  if (pts.empty()) return;
  body_ << (closed ? "<polygon" : "<polyline") << " points=\"";
  for (const auto& p : pts) body_ << px(sx(p.first)) << ',' << px(sy(p.second)) << ' ';
  body_ << "\" fill=\"" << fill << "\" stroke=\"" << stroke << "\" stroke-width=\"" << px(width_m * scale_)
        << "\" stroke-linejoin=\"round\"";
  if (!dash.empty()) body_ << " stroke-dasharray=\"" << dash << "\"";
  body_ << "/>\n";
}

void SvgDocument::text(double x, double y, const std::string& s, double size_m, const std::string& fill) {
  body_ << "<text x=\"" << px(sx(x)) << "\" y=\"" << px(sy(y)) << "\" font-size=\"" << px(size_m * scale_)
        << "\" font-family=\"sans-serif\" fill=\"" << fill << "\">" << xmlEscape(s) << "</text>\n";
}

void SvgDocument::caption(double x, double y, const std::string& s, double size_px, const std::string& fill) {
  body_ << "<text x=\"" << px(x) << "\" y=\"" << px(y) << "\" font-size=\"" << px(size_px)
        << "\" font-family=\"sans-serif\" fill=\"" << fill << "\">" << xmlEscape(s) << "</text>\n";
}

void SvgDocument::image(double x0, double y0, double x1, double y1, const RgbImage& img, double opacity) {
  body_ << "<image x=\"" << px(sx(x0)) << "\" y=\"" << px(sy(y1)) << "\" width=\"" << px((x1 - x0) * scale_)
        << "\" height=\"" << px((y1 - y0) * scale_) << "\" preserveAspectRatio=\"none\" opacity=\""
        << num(opacity) << "\" style=\"image-rendering:pixelated\" href=\"data:image/png;base64,"
        << base64(encodePng(img)) << "\"/>\n";
}

void SvgDocument::reserve(const PixelBox& box) {
  reserved_.push_back(box);
}

PixelBox SvgDocument::labelBox(double cx, double cy, const std::string& s, double size_px) {
  // Sans-serif digits and most lower-case letters advance about 0.6 em (0.64 for DejaVu Sans digits);
  // the halo adds 0.2 em round the text.
  const double w = 0.64 * size_px * static_cast<double>(s.size()) + 0.4 * size_px;
  const double h = 1.4 * size_px;
  return {cx - 0.5 * w, cy - 0.5 * h, cx + 0.5 * w, cy + 0.5 * h};
}

bool SvgDocument::label(double x, double y, const std::string& s, double size_px, double gap_px, bool force) {
  const double px0 = sx(x), py0 = sy(y);
  const PixelBox unit = labelBox(0.0, 0.0, s, size_px);
  const double hw = 0.5 * (unit.x1 - unit.x0), hh = 0.5 * (unit.y1 - unit.y0);
  // Directions clockwise from north-east in picture pixels (y down).
  static const std::array<std::array<double, 2>, 8> dirs = {
      {{1, -1}, {1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}}};
  auto spot = [&](int k) {
    const auto& d = dirs[static_cast<std::size_t>(k % 8)];
    static const std::array<double, 4> rings = {1.0, 3.0, 6.0, 10.0};
    const double gap = rings[static_cast<std::size_t>(k / 8)] * gap_px;
    const double diag = (d[0] != 0 && d[1] != 0) ? 0.7071 : 1.0;
    return labelBox(px0 + d[0] * (diag * gap + hw), py0 + d[1] * (diag * gap + hh), s, size_px);
  };
  auto inside = [&](const PixelBox& b) {
    return b.x0 >= 0.0 && b.y0 >= 0.0 && b.x1 <= width_px_ && b.y1 <= height_px_;
  };
  auto clear = [&](const PixelBox& b) {
    for (const auto& o : labels_)
      if (o.overlaps(b)) return false;
    for (const auto& o : reserved_)
      if (o.overlaps(b)) return false;
    return true;
  };
  int chosen = -1;
  const int spots = force ? 32 : 16;
  for (int k = 0; k < spots && chosen < 0; ++k)
    if (const PixelBox b = spot(k); inside(b) && clear(b)) chosen = k;
  if (chosen < 0 && force) {
    chosen = 0;
    for (int k = 0; k < spots; ++k)
      if (inside(spot(k))) {
        chosen = k;
        break;
      }
  }
  if (chosen < 0) return false;
  const PixelBox b = spot(chosen);
  const double cx = 0.5 * (b.x0 + b.x1), cy = 0.5 * (b.y0 + b.y1);
  if (chosen >= 8) {  // leader line from the point to the near edge of the far box
    const double ex = std::clamp(px0, b.x0, b.x1), ey = std::clamp(py0, b.y0, b.y1);
    body_ << "<line x1=\"" << px(px0) << "\" y1=\"" << px(py0) << "\" x2=\"" << px(ex) << "\" y2=\"" << px(ey)
          << "\" stroke=\"#333333\" stroke-width=\"0.8\"/>\n";
  }
  body_ << "<rect class=\"label\" x=\"" << px(b.x0) << "\" y=\"" << px(b.y0) << "\" width=\""
        << px(b.x1 - b.x0) << "\" height=\"" << px(b.y1 - b.y0) << "\" rx=\"" << px(0.3 * size_px)
        << "\" fill=\"#ffffff\" fill-opacity=\"0.8\"/>\n<text x=\"" << px(cx) << "\" y=\""
        << px(cy + 0.36 * size_px) << "\" font-size=\"" << px(size_px)
        << "\" font-family=\"sans-serif\" text-anchor=\"middle\" fill=\"#000\">" << xmlEscape(s)
        << "</text>\n";
  labels_.push_back(b);
  return true;
}

std::string SvgDocument::str() const {
  std::ostringstream out;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width_px_ << "\" height=\"" << height_px_
      << "\" viewBox=\"0 0 " << width_px_ << ' ' << height_px_ << "\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n"
      << body_.str() << "</svg>\n";
  return out.str();
}

void SvgDocument::write(const std::string& path) const {
  writeText(path, str());
}

std::string categoricalColour(std::size_t i) {
  // Okabe & Ito (2008), "Color Universal Design": blue, orange, bluish green, vermillion, reddish
  // purple, sky blue, black, yellow (yellow last: it is faint on white).
  static const std::array<const char*, 8> k = {"#0072b2", "#e69f00", "#009e73", "#d55e00",
                                               "#cc79a7", "#56b4e9", "#000000", "#f0e442"};
  return k[i % k.size()];
}

std::string lineChartSvg(const std::string& title, const std::string& x_label, const std::string& y_label,
                         const std::vector<ChartSeries>& series, double y_min, double y_max,
                         const std::string& note) {
  const double note_h = note.empty() ? 0.0 : 18.0;
  const double W = 640, H = 400 + note_h, left = 64, right = 16, top = 36, bottom = 52 + note_h;
  double x_min = 0.0, x_max = 1.0;
  bool any = false;
  for (const auto& s : series)
    for (const auto& p : s.points) {
      if (!any) x_min = x_max = p.first;
      x_min = std::min(x_min, p.first);
      x_max = std::max(x_max, p.first);
      any = true;
    }
  if (x_max <= x_min) x_max = x_min + 1.0;
  if (y_max <= y_min) y_max = y_min + 1.0;
  auto X = [&](double x) { return left + (x - x_min) / (x_max - x_min) * (W - left - right); };
  auto Y = [&](double y) { return H - bottom - (y - y_min) / (y_max - y_min) * (H - top - bottom); };

  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 "
    << W << ' ' << H
    << "\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n";
  o << "<text x=\"" << W / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" << xmlEscape(title)
    << "</text>\n";
  // Whole-number x (scan numbers) gets whole-number ticks.
  bool whole_x = true;
  for (const auto& s : series)
    for (const auto& p : s.points) whole_x = whole_x && p.first == std::round(p.first);
  const double xs = whole_x ? std::max(1.0, tickStep(x_max - x_min, 8)) : tickStep(x_max - x_min, 8);
  const double ys = tickStep(y_max - y_min, 5);
  for (double x = std::ceil(x_min / xs) * xs; x <= x_max + 1e-9; x += xs)
    o << "<line x1=\"" << px(X(x)) << "\" y1=\"" << px(Y(y_min)) << "\" x2=\"" << px(X(x)) << "\" y2=\""
      << px(Y(y_max)) << "\" stroke=\"#e4e4e4\"/>\n<text x=\"" << px(X(x)) << "\" y=\"" << px(H - bottom + 16)
      << "\" text-anchor=\"middle\" font-size=\"11\">" << num(x) << "</text>\n";
  for (double y = std::ceil(y_min / ys) * ys; y <= y_max + 1e-9; y += ys)
    o << "<line x1=\"" << px(X(x_min)) << "\" y1=\"" << px(Y(y)) << "\" x2=\"" << px(X(x_max)) << "\" y2=\""
      << px(Y(y)) << "\" stroke=\"#e4e4e4\"/>\n<text x=\"" << px(left - 6) << "\" y=\"" << px(Y(y) + 4)
      << "\" text-anchor=\"end\" font-size=\"11\">" << num(y) << "</text>\n";
  o << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << W - left - right << "\" height=\""
    << H - top - bottom << "\" fill=\"none\" stroke=\"#444\"/>\n";
  o << "<text x=\"" << (left + W - right) / 2 << "\" y=\"" << H - note_h - 12
    << "\" text-anchor=\"middle\" font-size=\"12\">" << xmlEscape(x_label) << "</text>\n";
  o << "<text transform=\"translate(16," << (top + H - bottom) / 2
    << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"12\">" << xmlEscape(y_label) << "</text>\n";
  if (!note.empty())
    o << "<text x=\"" << left << "\" y=\"" << H - 8 << "\" font-size=\"11\" fill=\"#444\">" << xmlEscape(note)
      << "</text>\n";
  for (const auto& s : series) {
    o << "<polyline fill=\"none\" stroke=\"" << s.colour << "\" stroke-width=\"2\"";
    if (!s.dash.empty()) o << " stroke-dasharray=\"" << s.dash << "\"";
    o << " points=\"";
    for (const auto& p : s.points) o << px(X(p.first)) << ',' << px(Y(p.second)) << ' ';
    o << "\"/>\n";
    for (const auto& p : s.points)
      o << "<circle cx=\"" << px(X(p.first)) << "\" cy=\"" << px(Y(p.second)) << "\" r=\"3\" fill=\""
        << s.colour << "\"/>\n";
  }
  // The legend last, on a white box, so it stays readable over the curves.
  if (!series.empty()) {
    std::size_t longest = 0;
    for (const auto& s : series) longest = std::max(longest, s.label.size());
    o << "<rect x=\"" << left + 6 << "\" y=\"" << top + 6 << "\" width=\""
      << px(40 + 6.5 * static_cast<double>(longest)) << "\" height=\"" << 16 * series.size() + 4
      << "\" fill=\"#fff\" fill-opacity=\"0.85\" stroke=\"#ccc\"/>\n";
  }
  double legend_y = top + 16;
  for (const auto& s : series) {
    o << "<line x1=\"" << left + 12 << "\" y1=\"" << legend_y << "\" x2=\"" << left + 32 << "\" y2=\""
      << legend_y << "\" stroke=\"" << s.colour << "\" stroke-width=\"2\"";
    if (!s.dash.empty()) o << " stroke-dasharray=\"" << s.dash << "\"";
    o << "/><text x=\"" << left + 38 << "\" y=\"" << legend_y + 4 << "\" font-size=\"11\">"
      << xmlEscape(s.label) << "</text>\n";
    legend_y += 16;
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace vantage::io
