// A minimal SVG plot writer for the examples' figures (scatter and line series with axes, ticks,
// labels and a legend), so examples need no plotting dependency.
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "motiongen/core/error.hpp"

namespace motiongen::examples {

class SvgPlot {
 public:
  SvgPlot(std::string title, std::string x_label, std::string y_label)
      : title_(std::move(title)), x_label_(std::move(x_label)), y_label_(std::move(y_label)) {}

  /// Points coloured by `value` in [0, 1] (viridis-like ramp); empty `value` uses `color`.
  void scatter(const std::vector<double>& x, const std::vector<double>& y, const std::string& label,
               const std::string& color, const std::vector<double>& value = {}) {
    check(x.size() == y.size(), "SvgPlot::scatter: x and y differ in length");
    series_.push_back({x, y, value, label, color, false});
  }
  void line(const std::vector<double>& x, const std::vector<double>& y, const std::string& label,
            const std::string& color) {
    check(x.size() == y.size(), "SvgPlot::line: x and y differ in length");
    series_.push_back({x, y, {}, label, color, true});
  }
  void set_equal_aspect(bool equal) { equal_aspect_ = equal; }

  void write(const std::filesystem::path& path) const {
    const double W = 720, H = 540, L = 80, R = 170, T = 50, B = 60;
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    for (const auto& s : series_)
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        x0 = std::min(x0, s.x[i]);
        x1 = std::max(x1, s.x[i]);
        y0 = std::min(y0, s.y[i]);
        y1 = std::max(y1, s.y[i]);
      }
    if (!(x1 > x0)) x1 = x0 + 1;
    if (!(y1 > y0)) y1 = y0 + 1;
    const double pw = W - L - R, ph = H - T - B;
    if (equal_aspect_) {
      const double sx = (x1 - x0) / pw, sy = (y1 - y0) / ph, s = std::max(sx, sy);
      const double cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
      x0 = cx - s * pw / 2;
      x1 = cx + s * pw / 2;
      y0 = cy - s * ph / 2;
      y1 = cy + s * ph / 2;
    }
    auto X = [&](double v) { return L + (v - x0) / (x1 - x0) * pw; };
    auto Y = [&](double v) { return T + ph - (v - y0) / (y1 - y0) * ph; };
    std::ostringstream o;
    o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
      << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' fill='white'/>\n";
    o << "<text x='" << W / 2 << "' y='25' text-anchor='middle' font-size='15'>" << title_ << "</text>\n";
    o << "<rect x='" << L << "' y='" << T << "' width='" << pw << "' height='" << ph << "' fill='none' stroke='black'/>\n";
    for (int k = 0; k <= 5; ++k) {
      const double xv = x0 + (x1 - x0) * k / 5, yv = y0 + (y1 - y0) * k / 5;
      o << "<text x='" << X(xv) << "' y='" << T + ph + 18 << "' text-anchor='middle'>" << tick(xv) << "</text>\n";
      o << "<text x='" << L - 6 << "' y='" << Y(yv) + 4 << "' text-anchor='end'>" << tick(yv) << "</text>\n";
      o << "<line x1='" << X(xv) << "' y1='" << T << "' x2='" << X(xv) << "' y2='" << T + ph
        << "' stroke='#ddd'/><line x1='" << L << "' y1='" << Y(yv) << "' x2='" << L + pw << "' y2='" << Y(yv)
        << "' stroke='#ddd'/>\n";
    }
    o << "<text x='" << L + pw / 2 << "' y='" << H - 15 << "' text-anchor='middle'>" << x_label_ << "</text>\n";
    o << "<text transform='translate(20," << T + ph / 2 << ") rotate(-90)' text-anchor='middle'>" << y_label_
      << "</text>\n";
    int legend = 0;
    for (const auto& s : series_) {
      if (s.is_line) {
        o << "<polyline fill='none' stroke='" << s.color << "' stroke-width='1.5' points='";
        for (std::size_t i = 0; i < s.x.size(); ++i) o << X(s.x[i]) << "," << Y(s.y[i]) << " ";
        o << "'/>\n";
      } else {
        for (std::size_t i = 0; i < s.x.size(); ++i)
          o << "<circle cx='" << X(s.x[i]) << "' cy='" << Y(s.y[i]) << "' r='1.6' fill='"
            << (s.value.empty() ? s.color : ramp(s.value[i])) << "' fill-opacity='0.7'/>\n";
      }
      const double ly = T + 15 + 20 * legend++;
      o << "<rect x='" << L + pw + 12 << "' y='" << ly - 9 << "' width='12' height='12' fill='" << s.color << "'/>"
        << "<text x='" << L + pw + 30 << "' y='" << ly + 1 << "'>" << s.label << "</text>\n";
    }
    o << "</svg>\n";
    std::ofstream f(path);
    check(static_cast<bool>(f), "cannot write plot '", path.string(), "'");
    f << o.str();
  }

 private:
  struct Series {
    std::vector<double> x, y, value;
    std::string label, color;
    bool is_line;
  };
  static std::string tick(double v) {
    std::ostringstream s;
    s.precision(3);
    s << (std::abs(v) < 1e-12 ? 0.0 : v);
    return s.str();
  }
  static std::string ramp(double t) {  // dark blue -> green -> yellow
    t = std::isfinite(t) ? std::min(1.0, std::max(0.0, t)) : 0.0;
    const int r = static_cast<int>(68 + t * (253 - 68)), g = static_cast<int>(1 + t * (231 - 1)),
              b = static_cast<int>(84 + (t < 0.5 ? t * 2 * (140 - 84) : (1 - t) * 2 * (140 - 37) + 37 - 37));
    std::ostringstream s;
    s << "rgb(" << r << "," << g << "," << b << ")";
    return s.str();
  }

  std::string title_, x_label_, y_label_;
  std::vector<Series> series_;
  bool equal_aspect_ = false;
};

}  // namespace motiongen::examples
