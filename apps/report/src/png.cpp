#include "gridfuse/report/png.hpp"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "gridfuse/error.hpp"

namespace gridfuse::report {

namespace {

constexpr std::array<std::uint32_t, 256> makeCrcTable() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    t[n] = c;
  }
  return t;
}

std::uint32_t crc32(const std::string& data, std::size_t from) {
  static constexpr auto kTable = makeCrcTable();
  std::uint32_t c = 0xFFFFFFFFU;
  for (std::size_t i = from; i < data.size(); ++i) {
    c = kTable[(c ^ static_cast<std::uint8_t>(data[i])) & 0xFFU] ^ (c >> 8);
  }
  return c ^ 0xFFFFFFFFU;
}

void put32(std::string& s, std::uint32_t v) {
  for (int sh = 24; sh >= 0; sh -= 8) s.push_back(static_cast<char>((v >> sh) & 0xFFU));
}

void chunk(std::string& png, const char* type, const std::string& payload) {
  put32(png, static_cast<std::uint32_t>(payload.size()));
  std::string body(type, 4);
  body += payload;
  png += body;
  put32(png, crc32(body, 0));
}

}  // namespace

std::string encodePng(int width, int height, const std::vector<std::uint8_t>& rgb) {
  // Raw scanlines: filter byte 0 + RGB.
  const std::size_t stride = static_cast<std::size_t>(width) * 3;
  std::string raw;
  raw.reserve((stride + 1) * static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) {
    raw.push_back('\0');
    raw.append(reinterpret_cast<const char*>(rgb.data()) + static_cast<std::size_t>(y) * stride,
               stride);
  }
  // zlib at level 6: maps are mostly runs of one colour and shrink by two orders of magnitude;
  // the output is a function of the input and zlib's version, so runs stay byte-identical.
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string z(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(z.data()), &size,
                reinterpret_cast<const Bytef*>(raw.data()), static_cast<uLong>(raw.size()),
                6) != Z_OK) {
    throw Error("PNG: zlib could not compress " + std::to_string(raw.size()) + " bytes");
  }
  z.resize(size);

  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr;
  put32(ihdr, static_cast<std::uint32_t>(width));
  put32(ihdr, static_cast<std::uint32_t>(height));
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);  // 8-bit, RGB, deflate, no filter, no interlace
  chunk(png, "IHDR", ihdr);
  chunk(png, "IDAT", z);
  chunk(png, "IEND", "");
  return png;
}

int defaultPngScale(const Grid& grid) {
  const int longest = std::max(grid.rows(), grid.cols());
  return std::clamp(800 / std::max(1, longest), 1, 8);
}

namespace {

// Fills cell (i, j) of a grid with `rows` × `cols` cells, drawn X right and +Y up.
void fillCell(std::vector<std::uint8_t>& rgb, int w, int cols, int scale, int i, int j,
              const std::array<std::uint8_t, 3>& c) {
  const int col = cols - 1 - j;
  for (int dy = 0; dy < scale; ++dy) {
    for (int dx = 0; dx < scale; ++dx) {
      const std::size_t p =
          (static_cast<std::size_t>(col * scale + dy) * static_cast<std::size_t>(w) +
           static_cast<std::size_t>(i * scale + dx)) *
          3;
      rgb[p] = c[0];
      rgb[p + 1] = c[1];
      rgb[p + 2] = c[2];
    }
  }
}

}  // namespace

std::string encodeCountPng(const Grid& grid, int scale, Background background) {
  scale = std::max(1, scale);
  // A perceptually ordered scale from pale yellow through orange and red to near black.
  constexpr std::array<std::array<double, 3>, 5> kStops{
      {{255, 237, 160}, {254, 178, 76}, {240, 59, 32}, {150, 0, 40}, {30, 0, 20}}};
  constexpr std::array<std::uint8_t, 3> kUnknownGrey{205, 205, 205};  // map_server's unknown
  const int w = grid.rows() * scale, h = grid.cols() * scale;
  const double mx = std::max(1, grid.data().maxCoeff());
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * h * 3, 255);
  for (int i = 0; i < grid.rows(); ++i) {
    for (int j = 0; j < grid.cols(); ++j) {
      const int v = grid(i, j);
      if (v <= 0) {
        if (v == kUnknown && background == Background::kEvidence)
          fillCell(rgb, w, grid.cols(), scale, i, j, kUnknownGrey);
        continue;  // free (and, for known maps, empty) stays white
      }
      const double t = mx <= 1 ? 1.0 : std::log1p(v) / std::log1p(mx);
      const double pos = t * (kStops.size() - 1);
      const auto k = std::min<std::size_t>(static_cast<std::size_t>(pos), kStops.size() - 2);
      const double f = pos - static_cast<double>(k);
      std::array<std::uint8_t, 3> c{};
      for (int ch = 0; ch < 3; ++ch) {
        c[ch] =
            static_cast<std::uint8_t>(std::lround(kStops[k][ch] * (1 - f) + kStops[k + 1][ch] * f));
      }
      fillCell(rgb, w, grid.cols(), scale, i, j, c);
    }
  }
  return encodePng(w, h, rgb);
}

std::string encodeFractionPng(const WeightGrid& grid, int scale) {
  scale = std::max(1, scale);
  const int w = grid.rows() * scale, h = grid.cols() * scale;
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * h * 3, 255);
  for (int i = 0; i < grid.rows(); ++i) {
    for (int j = 0; j < grid.cols(); ++j) {
      const double v = std::clamp(static_cast<double>(grid(i, j)), 0.0, 1.0);
      if (v <= 0) continue;
      const auto g = static_cast<std::uint8_t>(std::lround(255.0 * (1.0 - v)));
      fillCell(rgb, w, grid.cols(), scale, i, j, {g, g, g});
    }
  }
  return encodePng(w, h, rgb);
}

}  // namespace gridfuse::report
