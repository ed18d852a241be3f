#include "gridfuse/io/format.hpp"

#include <fmt/format.h>

#include <cmath>

namespace gridfuse {

std::string formatNumber(double v) { return fmt::format("{}", v); }

std::string formatQuantity(double v, std::string_view unit, int significant) {
  std::string s = fmt::format("{:.{}g}", v, significant);
  if (!unit.empty()) {
    s += ' ';
    s += unit;
  }
  return s;
}

std::string formatDuration(double seconds) {
  if (!std::isfinite(seconds)) return fmt::format("{} s", seconds);
  if (seconds < 1) return fmt::format("{:.0f} ms", seconds * 1000);
  if (seconds < 60) return fmt::format("{:.3g} s", seconds);
  const auto whole = static_cast<long long>(std::lround(seconds));
  if (whole < 3600) return fmt::format("{} min {:02} s", whole / 60, whole % 60);
  return fmt::format("{} h {:02} min", whole / 3600, whole / 60 % 60);
}

std::string formatDistance(double cm) {
  if (!std::isfinite(cm)) return fmt::format("{} cm", cm);
  if (std::abs(cm) < 100) return fmt::format("{:.0f} cm", cm);
  if (std::abs(cm) < 100000) return fmt::format("{:.1f} m", cm / 100);
  return fmt::format("{:.3g} km", cm / 100000);
}

}  // namespace gridfuse
