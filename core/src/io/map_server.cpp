#include "gridfuse/io/map_server.hpp"

#include <sstream>

namespace gridfuse {

std::string encodeMapPgm(const Grid& grid) {
  const int w = grid.rows(), h = grid.cols();
  std::string out = "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
  const std::size_t header = out.size();
  out.resize(header + static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    const int col = h - 1 - y;
    for (int x = 0; x < w; ++x) {
      out[header + static_cast<std::size_t>(y) * w + x] =
          static_cast<char>(grid(x, col) > 0 ? 0 : 254);
    }
  }
  return out;
}

std::string mapServerYaml(const Grid& grid, const std::string& image) {
  const auto& g = grid.geometry();
  std::ostringstream y;
  y << "image: " << image << "\n"
    << "resolution: " << g.cellCm() / 100.0 << "\n"
    << "origin: [" << g.origin().x() / 100.0 << ", " << g.origin().y() / 100.0 << ", 0.0]\n"
    << "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n";
  return y.str();
}

}  // namespace gridfuse
