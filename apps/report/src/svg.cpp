#include "gridfuse/report/svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace gridfuse::report {

namespace {

std::string num(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

// Text inside an SVG element.
std::string esc(const std::string& in) {
  std::string o;
  for (const char c : in) {
    if (c == '&')
      o += "&amp;";
    else if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else
      o += c;
  }
  return o;
}

constexpr const char* kColours[] = {"#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e",
                                    "#e6ab02", "#a6761d", "#666666", "#1f78b4", "#b2df8a"};
constexpr std::size_t kColourCount = sizeof kColours / sizeof kColours[0];

// Quantile q of sorted values, linear between order statistics (Hyndman & Fan type 7).
double quantile(const std::vector<double>& sorted, double q) {
  const double h = (static_cast<double>(sorted.size()) - 1) * q;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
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
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h
    << "\" font-family=\"sans-serif\" font-size=\"11\">"
    << "<text x=\"" << l << "\" y=\"14\">" << esc(title) << "</text>"
    << "<line x1=\"" << l << "\" y1=\"" << Y(ymin) << "\" x2=\"" << w - r << "\" y2=\"" << Y(ymin)
    << "\" stroke=\"#000\"/>"
    << "<line x1=\"" << l << "\" y1=\"" << t << "\" x2=\"" << l << "\" y2=\"" << Y(ymin)
    << "\" stroke=\"#000\"/>"
    << "<text x=\"4\" y=\"" << Y(ymax) + 4 << "\">" << num(ymax, 3) << "</text><text x=\"4\" y=\""
    << Y(ymin) << "\">" << num(ymin, 3) << "</text><text x=\"" << w - r - 30 << "\" y=\"" << h - 8
    << "\">cycle " << xmax << "</text>";
  for (std::size_t k = 0; k < series.size(); ++k) {
    const char* c = kColours[k % kColourCount];
    s << "<polyline fill=\"none\" stroke=\"" << c << "\" stroke-width=\"1.5\" points=\"";
    for (const auto& [x, y] : series[k]) s << X(x) << "," << Y(y) << " ";
    s << "\"/><text x=\"" << w - r + 8 << "\" y=\"" << t + 14 * k + 8 << "\" fill=\"" << c << "\">"
      << esc(names[k]) << "</text>";
  }
  s << "</svg>";
  return s.str();
}

BoxStats boxStats(std::vector<double> values) {
  BoxStats b;
  if (values.empty()) return b;
  std::sort(values.begin(), values.end());
  b.q1 = quantile(values, 0.25), b.median = quantile(values, 0.5), b.q3 = quantile(values, 0.75);
  const double iqr = b.q3 - b.q1, lo = b.q1 - 1.5 * iqr, hi = b.q3 + 1.5 * iqr;
  b.low = b.q1, b.high = b.q3;
  for (const double v : values) {
    if (v < lo || v > hi) {
      b.outliers.push_back(v);
      continue;
    }
    b.low = std::min(b.low, v), b.high = std::max(b.high, v);
  }
  return b;
}

std::string svgBoxPlot(const std::string& title, const std::vector<std::string>& groups,
                       const std::vector<std::string>& names,
                       const std::vector<std::vector<std::vector<double>>>& values) {
  const std::size_t K = names.size();
  const int box = 12, gap = 4, group_gap = 22, l = 56, t = 26, plot_h = 170, b = 36;
  const int group_w = static_cast<int>(K) * (box + gap) + group_gap;
  std::size_t longest = 0;
  for (const auto& n : names) longest = std::max(longest, n.size());
  const int legend_w = 36 + 7 * static_cast<int>(longest);  // ~7 px per character at 11 px
  const int w = l + static_cast<int>(groups.size()) * group_w + legend_w;
  const int h = std::max(t + plot_h + b, t + 14 * static_cast<int>(K) + 20);
  double ymin = INFINITY, ymax = -INFINITY;
  for (const auto& g : values)
    for (const auto& v : g)
      for (const double x : v) ymin = std::min(ymin, x), ymax = std::max(ymax, x);
  if (!(ymin <= ymax)) ymin = 0, ymax = 1;
  if (ymax - ymin < 1e-12) ymin -= 0.5, ymax += 0.5;
  // Levels at 1, 2 or 5 × 10^k, four to eight of them, the axis widened to whole levels.
  const double raw = (ymax - ymin) / 5;
  const double p10 = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw <= p10       ? p10
                      : raw <= 2 * p10 ? 2 * p10
                      : raw <= 5 * p10 ? 5 * p10
                                       : 10 * p10;
  ymin = std::floor(ymin / step) * step, ymax = std::ceil(ymax / step) * step;
  auto Y = [&](double y) { return t + plot_h * (1 - (y - ymin) / (ymax - ymin)); };
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"box-plot\" width=\"" << w
    << "\" height=\"" << h << "\" font-family=\"sans-serif\" font-size=\"11\">"
    << "<text x=\"" << l << "\" y=\"14\" font-weight=\"bold\">" << esc(title) << "</text>"
    << "<line x1=\"" << l << "\" y1=\"" << t << "\" x2=\"" << l << "\" y2=\"" << t + plot_h
    << "\" stroke=\"#000\"/>";
  const int levels = static_cast<int>(std::lround((ymax - ymin) / step));
  for (int k = 0; k <= levels; ++k) {
    const double y = ymin + step * k;
    s << "<line x1=\"" << l - 4 << "\" y1=\"" << Y(y) << "\" x2=\"" << w - legend_w << "\" y2=\""
      << Y(y) << "\" stroke=\"#ddd\"/><text x=\"" << l - 6 << "\" y=\"" << Y(y) + 4
      << "\" text-anchor=\"end\">" << num(std::abs(y) < step * 1e-9 ? 0.0 : y, 3) << "</text>";
  }
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const int x0 = l + 10 + static_cast<int>(g) * group_w;
    s << "<text x=\"" << x0 + (group_w - group_gap) / 2 << "\" y=\"" << t + plot_h + 16
      << "\" text-anchor=\"middle\">" << esc(groups[g]) << "</text>";
    for (std::size_t k = 0; k < K && k < values[g].size(); ++k) {
      if (values[g][k].empty()) continue;
      const BoxStats bs = boxStats(values[g][k]);
      const char* c = kColours[k % kColourCount];
      const double x = x0 + static_cast<double>(k) * (box + gap), cx = x + box / 2.0;
      s << "<g class=\"box\" stroke=\"" << c << "\"><line x1=\"" << cx << "\" y1=\"" << Y(bs.low)
        << "\" x2=\"" << cx << "\" y2=\"" << Y(bs.high) << "\"/><rect x=\"" << x << "\" y=\""
        << Y(bs.q3) << "\" width=\"" << box << "\" height=\"" << std::max(1.0, Y(bs.q1) - Y(bs.q3))
        << "\" fill=\"" << c << "\" fill-opacity=\"0.35\"/><line x1=\"" << x << "\" y1=\""
        << Y(bs.median) << "\" x2=\"" << x + box << "\" y2=\"" << Y(bs.median)
        << "\" stroke-width=\"2\"/>";
      for (const double o : bs.outliers)
        s << "<circle cx=\"" << cx << "\" cy=\"" << Y(o) << "\" r=\"2\" fill=\"none\"/>";
      s << "</g>";
    }
  }
  for (std::size_t k = 0; k < K; ++k) {
    const int y = t + 14 * static_cast<int>(k) + 8;
    s << "<rect x=\"" << w - legend_w + 10 << "\" y=\"" << y - 8
      << "\" width=\"10\" height=\"10\" fill=\"" << kColours[k % kColourCount] << "\"/><text x=\""
      << w - legend_w + 26 << "\" y=\"" << y + 1 << "\">" << esc(names[k]) << "</text>";
  }
  s << "</svg>";
  return s.str();
}

std::string svgCriticalDifference(const std::string& title, const std::vector<std::string>& names,
                                  const std::vector<double>& mean_rank, double cd,
                                  const std::vector<std::string>& letters) {
  const std::size_t K = names.size();
  std::vector<std::size_t> order(K);
  for (std::size_t k = 0; k < K; ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return mean_rank[a] < mean_rank[b]; });
  // Letters that join two or more algorithms are drawn as bars; a lone letter joins nothing.
  std::vector<std::pair<double, double>> bars;
  for (char letter = 'A'; letter <= 'Z'; ++letter) {
    double lo = INFINITY, hi = -INFINITY;
    int members = 0;
    for (std::size_t k = 0; k < K; ++k) {
      if (letters[k].find(letter) == std::string::npos) continue;
      ++members, lo = std::min(lo, mean_rank[k]), hi = std::max(hi, mean_rank[k]);
    }
    if (members >= 2) bars.emplace_back(lo, hi);
  }
  std::size_t longest = 0;
  for (const auto& n : names) longest = std::max(longest, n.size());
  const int l = std::max(150, 24 + 7 * (static_cast<int>(longest) + 7)), r = l, axis_y = 62;
  const int w = l + r + 60 * static_cast<int>(std::max<std::size_t>(K, 5));
  const int half = static_cast<int>((K + 1) / 2);
  const int bars_h = 8 * static_cast<int>(bars.size());
  const int label_y0 = axis_y + 16 + bars_h;
  const int h = label_y0 + 16 * half + 8;
  const double span = std::max<double>(1, static_cast<double>(K) - 1);
  auto X = [&](double rank) { return l + (w - l - r) * (rank - 1) / span; };
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"cd-diagram\" width=\"" << w
    << "\" height=\"" << h << "\" font-family=\"sans-serif\" font-size=\"11\">"
    << "<text x=\"8\" y=\"14\" font-weight=\"bold\">" << esc(title) << "</text>"
    << "<line class=\"cd-axis\" x1=\"" << X(1) << "\" y1=\"" << axis_y << "\" x2=\""
    << X(static_cast<double>(K)) << "\" y2=\"" << axis_y << "\" stroke=\"#000\"/>";
  for (std::size_t k = 1; k <= K; ++k) {
    const double x = X(static_cast<double>(k));
    s << "<line x1=\"" << x << "\" y1=\"" << axis_y - 5 << "\" x2=\"" << x << "\" y2=\"" << axis_y
      << "\" stroke=\"#000\"/><text x=\"" << x << "\" y=\"" << axis_y - 8
      << "\" text-anchor=\"middle\">" << k << "</text>";
  }
  s << "<text x=\"" << X(1) - 8 << "\" y=\"" << axis_y + 4
    << "\" text-anchor=\"end\">mean rank (1 = best)</text>";
  // The critical difference, drawn to scale above the axis.
  s << "<g class=\"cd-bar\"><line x1=\"" << X(1) << "\" y1=\"30\" x2=\""
    << X(1 + std::min(cd, span)) << "\" y2=\"30\" stroke=\"#000\" stroke-width=\"2\"/><text x=\""
    << X(1 + std::min(cd, span)) + 6 << "\" y=\"34\">CD = " << num(cd, 3) << "</text></g>";
  for (std::size_t g = 0; g < bars.size(); ++g) {
    const double y = axis_y + 10 + 8 * static_cast<double>(g);
    s << "<line class=\"cd-group\" x1=\"" << X(bars[g].first) - 3 << "\" y1=\"" << y << "\" x2=\""
      << X(bars[g].second) + 3 << "\" y2=\"" << y << "\" stroke=\"#000\" stroke-width=\"3\"/>";
  }
  for (std::size_t i = 0; i < K; ++i) {
    const std::size_t k = order[i];
    const bool left = static_cast<int>(i) < half;
    const int row = left ? static_cast<int>(i) : static_cast<int>(K - 1 - i);
    const double x = X(mean_rank[k]), y = label_y0 + 16 * row;
    const double end = left ? l - 10 : w - r + 10;
    s << "<polyline class=\"cd-algorithm\" fill=\"none\" stroke=\"#444\" points=\"" << x << ","
      << axis_y << " " << x << "," << y << " " << end << "," << y << "\"/><text x=\""
      << (left ? end - 4 : end + 4) << "\" y=\"" << y + 4 << "\" text-anchor=\""
      << (left ? "end" : "start") << "\">" << esc(names[k]) << " (" << num(mean_rank[k], 3)
      << ")</text>";
  }
  s << "</svg>";
  return s.str();
}

}  // namespace gridfuse::report
