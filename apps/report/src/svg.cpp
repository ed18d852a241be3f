#include "gridfuse/report/svg.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace gridfuse::report {

namespace {

std::string num(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

}  // namespace

std::string svgLinePlot(const std::string& title, const std::vector<std::string>& names,
                        const std::vector<std::vector<std::pair<int, double>>>& series) {
  const int w = 560, h = 220, l = 40, r = 110, t = 24, b = 28;
  double ymin = 0, ymax = 1;
  int xmax = 1;
  for (const auto& s : series)
    for (const auto& [x, y] : s) {
      ymin = std::min(ymin, y), ymax = std::max(ymax, y), xmax = std::max(xmax, x);
    }
  auto X = [&](double x) { return l + (w - l - r) * x / xmax; };
  auto Y = [&](double y) { return t + (h - t - b) * (1 - (y - ymin) / (ymax - ymin)); };
  static const char* kColours[] = {"#1b9e77", "#d95f02", "#7570b3", "#e7298a",
                                   "#66a61e", "#e6ab02", "#a6761d", "#666666"};
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h
    << "\" font-family=\"sans-serif\" font-size=\"11\">"
    << "<text x=\"" << l << "\" y=\"14\">" << title << "</text>"
    << "<line x1=\"" << l << "\" y1=\"" << Y(ymin) << "\" x2=\"" << w - r << "\" y2=\"" << Y(ymin)
    << "\" stroke=\"#000\"/>"
    << "<line x1=\"" << l << "\" y1=\"" << t << "\" x2=\"" << l << "\" y2=\"" << Y(ymin)
    << "\" stroke=\"#000\"/>"
    << "<text x=\"4\" y=\"" << Y(ymax) + 4 << "\">" << num(ymax, 3) << "</text><text x=\"4\" y=\""
    << Y(ymin) << "\">" << num(ymin, 3) << "</text><text x=\"" << w - r - 30 << "\" y=\"" << h - 8
    << "\">cycle " << xmax << "</text>";
  for (std::size_t k = 0; k < series.size(); ++k) {
    const char* c = kColours[k % 8];
    s << "<polyline fill=\"none\" stroke=\"" << c << "\" stroke-width=\"1.5\" points=\"";
    for (const auto& [x, y] : series[k]) s << X(x) << "," << Y(y) << " ";
    s << "\"/><text x=\"" << w - r + 8 << "\" y=\"" << t + 14 * k + 8 << "\" fill=\"" << c << "\">"
      << names[k] << "</text>";
  }
  s << "</svg>";
  return s.str();
}

}  // namespace gridfuse::report
