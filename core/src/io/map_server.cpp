#include "gridfuse/io/map_server.hpp"

#include <yaml-cpp/yaml.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <sstream>
#include <vector>

#include "gridfuse/error.hpp"
#include "gridfuse/io/atomic_file.hpp"

namespace gridfuse {

namespace {

#if defined(__SSE2__)
// r[i] byte j → r[j] byte i: four rounds of interleaving pairs of rows, bytes to quadwords.
void transpose16x16(__m128i r[16]) {
  __m128i t[16];
  for (std::size_t i = 0; i < 8; ++i) {
    t[2 * i] = _mm_unpacklo_epi8(r[2 * i], r[2 * i + 1]);
    t[2 * i + 1] = _mm_unpackhi_epi8(r[2 * i], r[2 * i + 1]);
  }
  __m128i u[16];
  for (std::size_t i = 0; i < 4; ++i) {
    u[4 * i] = _mm_unpacklo_epi16(t[4 * i], t[4 * i + 2]);
    u[4 * i + 1] = _mm_unpackhi_epi16(t[4 * i], t[4 * i + 2]);
    u[4 * i + 2] = _mm_unpacklo_epi16(t[4 * i + 1], t[4 * i + 3]);
    u[4 * i + 3] = _mm_unpackhi_epi16(t[4 * i + 1], t[4 * i + 3]);
  }
  __m128i v[16];
  for (std::size_t i = 0; i < 2; ++i) {
    for (std::size_t k = 0; k < 4; ++k) {
      v[8 * i + 2 * k] = _mm_unpacklo_epi32(u[8 * i + k], u[8 * i + 4 + k]);
      v[8 * i + 2 * k + 1] = _mm_unpackhi_epi32(u[8 * i + k], u[8 * i + 4 + k]);
    }
  }
  for (std::size_t k = 0; k < 8; ++k) {
    r[2 * k] = _mm_unpacklo_epi64(v[k], v[8 + k]);
    r[2 * k + 1] = _mm_unpackhi_epi64(v[k], v[8 + k]);
  }
}

// Four shades (0–255, in 32-bit lanes) × 4 packed into 16 bytes.
__m128i packShades(__m128i a, __m128i b, __m128i c, __m128i d) {
  return _mm_packus_epi16(_mm_packs_epi32(a, b), _mm_packs_epi32(c, d));
}
#endif

// Rows of the picture run down +Y: pixel (x, y) shows grid cell (x, cols − 1 − y), shaded by
// `shade(cell value)`. With SSE2, `shade16(cells, bytes)` shades 16 consecutive cells at once
// (returning false for `shade` to do them instead) and the picture is made of 16 × 16 blocks
// transposed in registers; the rest, and every cell without SSE2, one at a time.
template <typename T, typename F, typename F16>
std::string encodePgm(const BasicGrid<T>& grid, F&& shade, [[maybe_unused]] F16&& shade16) {
  const int w = grid.rows(), h = grid.cols();
  std::string out = "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
  const std::size_t header = out.size();
  out.resize(header + static_cast<std::size_t>(w) * h);
  const T* const src = grid.data().data();
  auto* const img = reinterpret_cast<unsigned char*>(out.data() + header);
  // Image rows are grid columns: a rectangle is walked in tiles, and within a tile each grid
  // row's cells are read in order (reading a tile column by column would touch a page per cell).
  const auto rect = [&](int x_begin, int x_end, int c_begin, int c_end) {
    constexpr int kTile = 64;
    for (int x0 = x_begin; x0 < x_end; x0 += kTile) {
      const int x1 = std::min(x_end, x0 + kTile);
      for (int c0 = c_begin; c0 < c_end; c0 += kTile) {
        const int c1 = std::min(c_end, c0 + kTile);
        for (int x = x0; x < x1; ++x) {
          const T* __restrict__ const row = src + static_cast<long>(x) * h;
          unsigned char* __restrict__ const column = img + x;
          for (int col = c0; col < c1; ++col)
            column[static_cast<long>(h - 1 - col) * w] =
                static_cast<unsigned char>(shade(row[col]));
        }
      }
    }
  };
#if defined(__SSE2__)
  const int w16 = w / 16 * 16, h16 = h / 16 * 16;
  for (int x0 = 0; x0 < w16; x0 += 16) {
    for (int c0 = 0; c0 < h16; c0 += 16) {
      __m128i r[16];
      for (int i = 0; i < 16; ++i) {
        const T* const cells = src + static_cast<long>(x0 + i) * h + c0;
        if (!shade16(cells, r[i])) {
          alignas(16) unsigned char bytes[16];
          for (int j = 0; j < 16; ++j) bytes[j] = static_cast<unsigned char>(shade(cells[j]));
          r[i] = _mm_load_si128(reinterpret_cast<const __m128i*>(bytes));
        }
      }
      transpose16x16(r);  // r[j]: column c0 + j of the 16 grid rows
      for (int j = 0; j < 16; ++j) {
        _mm_storeu_si128(
            reinterpret_cast<__m128i*>(img + static_cast<long>(h - 1 - (c0 + j)) * w + x0), r[j]);
      }
    }
  }
  rect(0, w16, h16, h);
  rect(w16, w, 0, h);
#else
  rect(0, w, 0, h);
#endif
  return out;
}

const char* modeName(MapMode mode) {
  switch (mode) {
    case MapMode::kTrinary:
      return "trinary";
    case MapMode::kScale:
      return "scale";
    case MapMode::kRaw:
      return "raw";
  }
  return "trinary";
}

struct Pgm {
  int width = 0, height = 0, maxval = 255;
  std::vector<int> pixels;  // row-major from the top
};

// P5 (binary, 8 or 16 bit) or P2 (ASCII) with '#' comments in the header.
Pgm readPgm(const std::filesystem::path& file) {
  const std::string bytes = readWholeFile(file, "map image");
  std::size_t pos = 0;
  const auto fail = [&](const std::string& what) -> void {
    throw DataError(file.string() + ": " + what);
  };
  const auto skipSpace = [&] {
    while (pos < bytes.size()) {
      if (bytes[pos] == '#') {
        while (pos < bytes.size() && bytes[pos] != '\n') ++pos;
      } else if (std::isspace(static_cast<unsigned char>(bytes[pos]))) {
        ++pos;
      } else {
        break;
      }
    }
  };
  const auto number = [&](const char* what) {
    skipSpace();
    long v = 0;
    const std::size_t start = pos;
    while (pos < bytes.size() && std::isdigit(static_cast<unsigned char>(bytes[pos])) &&
           v <= 1'000'000'000L) {
      v = v * 10 + (bytes[pos++] - '0');
    }
    if (pos == start || v > 1'000'000'000L)
      fail(std::string("expected the ") + what + " at byte " + std::to_string(start));
    return v;
  };
  if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != '5' && bytes[1] != '2'))
    fail(
        "not a PGM image (expected P5 or P2; convert PNG maps with e.g. `convert map.png "
        "map.pgm`)");
  const bool ascii = bytes[1] == '2';
  pos = 2;
  Pgm p;
  const long w = number("width"), h = number("height"), mx = number("maximum value");
  constexpr long kMaxPixels = 1L << 26;  // as a global map's default limit (8192 x 8192)
  if (w <= 0 || h <= 0 || w * h > kMaxPixels) {
    fail("implausible size " + std::to_string(w) + " x " + std::to_string(h) + " (at most " +
         std::to_string(kMaxPixels) + " pixels)");
  }
  if (mx <= 0 || mx > 65535) fail("maximum value must be 1..65535, got " + std::to_string(mx));
  p.width = static_cast<int>(w);
  p.height = static_cast<int>(h);
  p.maxval = static_cast<int>(mx);
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  if (ascii && (bytes.size() - pos) / 2 + 1 < n) {  // a digit and a separator per pixel at least
    fail("truncated: " + std::to_string(n) + " pixels expected");
  }
  p.pixels.resize(n);
  if (ascii) {
    for (std::size_t i = 0; i < n; ++i) p.pixels[i] = static_cast<int>(number("pixel value"));
  } else {
    ++pos;  // the single whitespace after the maximum value
    const std::size_t bpp = mx > 255 ? 2 : 1;
    if (bytes.size() < pos + n * bpp)
      fail("truncated: " + std::to_string(n) + " pixels expected, the file holds " +
           std::to_string((bytes.size() - std::min(pos, bytes.size())) / bpp));
    for (std::size_t i = 0; i < n; ++i) {
      const auto b0 = static_cast<unsigned char>(bytes[pos + i * bpp]);
      p.pixels[i] =
          bpp == 1 ? b0 : (b0 << 8) | static_cast<unsigned char>(bytes[pos + i * bpp + 1]);
    }
  }
  for (int& v : p.pixels) v = static_cast<int>(std::lround(255.0 * v / p.maxval));
  return p;
}

}  // namespace

std::vector<std::int8_t> occupancyData(const Grid& decision, const WeightGrid* probability) {
  const GridGeometry& g = decision.geometry();
  std::vector<std::int8_t> out(static_cast<std::size_t>(g.cells()));
  const auto& d = decision.data();
  std::size_t k = 0;
  for (int j = 0; j < g.cols(); ++j) {
    for (int i = 0; i < g.rows(); ++i, ++k) {
      const std::int32_t v = d(i, j);
      if (v == kUnknown) {
        out[k] = -1;
      } else if (probability) {
        const float q = std::clamp(probability->data()(i, j), 0.0f, 1.0f);
        out[k] = static_cast<std::int8_t>(std::lround(q * 100.0f));
      } else {
        out[k] = v > 0 ? 100 : 0;
      }
    }
  }
  return out;
}

std::string encodeMapPgm(const Grid& grid) {
  const auto shade = [](std::int32_t v) {
    return v > 0 ? kPgmOccupied : (v == kFree ? kPgmFree : kPgmUnknown);
  };
#if defined(__SSE2__)
  const auto shade16 = [](const std::int32_t* cells, __m128i& bytes) {
    const auto four = [&](std::ptrdiff_t k) {
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(cells + 4 * k));
      const __m128i occupied = _mm_cmpgt_epi32(v, _mm_setzero_si128());
      const __m128i free = _mm_cmpeq_epi32(v, _mm_set1_epi32(kFree));
      const __m128i s = _mm_or_si128(_mm_andnot_si128(free, _mm_set1_epi32(kPgmUnknown)),
                                     _mm_and_si128(free, _mm_set1_epi32(kPgmFree)));
      return _mm_or_si128(_mm_andnot_si128(occupied, s),
                          _mm_and_si128(occupied, _mm_set1_epi32(kPgmOccupied)));
    };
    bytes = packShades(four(0), four(1), four(2), four(3));
    return true;
  };
#else
  const auto shade16 = nullptr;
#endif
  return encodePgm(grid, shade, shade16);
}

std::string encodeProbabilityPgm(const WeightGrid& probability) {
  const auto shade = [](float q) {
    const double p = std::clamp(static_cast<double>(q), 0.0, 1.0);
    const double v = 255.0 * (1.0 - p);
    // std::lround without the call (over a third of this encoding's time): for v in [0.5, 256) the
    // sum v + 0.5 never rounds up to an integer the exact sum falls short of, so truncating it
    // rounds halves away from zero; [0, 0.5) is 0 (where 0.49999999999999994 + 0.5 would round to
    // 1); NaN keeps lround. Every float p gives lround's byte (all 2^32 checked).
    if (v >= 0.5) return static_cast<int>(v + 0.5);  // NOLINT(bugprone-incorrect-roundings)
    return v >= 0.0 ? 0 : static_cast<int>(std::lround(v));
  };
#if defined(__SSE2__)
  // The same double arithmetic two lanes at a time (clamping by max and min equals std::clamp
  // off NaN, −0.0 shading as 0.0); cells holding a NaN go to `shade`.
  const auto shade16 = [](const float* cells, __m128i& bytes) {
    const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0), half = _mm_set1_pd(0.5);
    const __m128d scale = _mm_set1_pd(255.0);
    const auto two = [&](__m128d q) {
      const __m128d p = _mm_min_pd(_mm_max_pd(q, zero), one);
      const __m128d v = _mm_mul_pd(scale, _mm_sub_pd(one, p));
      const __m128i rounded = _mm_cvttpd_epi32(_mm_add_pd(v, half));  // in the low two lanes
      const __m128i kept = _mm_castpd_si128(_mm_cmpge_pd(v, half));   // two 64-bit lanes
      return _mm_and_si128(rounded, _mm_shuffle_epi32(kept, _MM_SHUFFLE(0, 0, 2, 0)));
    };
    __m128i four[4];
    for (std::size_t k = 0; k < 4; ++k) {
      const __m128 q = _mm_loadu_ps(cells + 4 * k);
      if (_mm_movemask_ps(_mm_cmpunord_ps(q, q)) != 0) return false;
      const __m128i lo = two(_mm_cvtps_pd(q)), hi = two(_mm_cvtps_pd(_mm_movehl_ps(q, q)));
      four[k] = _mm_unpacklo_epi64(lo, hi);
    }
    bytes = packShades(four[0], four[1], four[2], four[3]);
    return true;
  };
#else
  const auto shade16 = nullptr;
#endif
  return encodePgm(probability, shade, shade16);
}

std::string mapServerYaml(const GridGeometry& g, const std::string& image, MapMode mode) {
  std::ostringstream y;
  y << "image: " << image << "\n"
    << "resolution: " << g.cellCm() / 100.0 << "\n"
    << "origin: [" << g.origin().x() / 100.0 << ", " << g.origin().y() / 100.0 << ", 0.0]\n"
    << "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: " << modeName(mode) << "\n";
  return y.str();
}

Grid readMapServer(const std::filesystem::path& yaml) {
  YAML::Node doc;
  try {
    doc = YAML::Load(readWholeFile(yaml, "map_server YAML"));
  } catch (const YAML::Exception& e) {
    throw DataError(yaml.string() + ": " + e.what());
  }
  const auto where = [&](const char* key) { return yaml.string() + ": " + key + ": "; };
  const auto get = [&](const char* key, auto fallback, bool required) {
    using T = decltype(fallback);
    const YAML::Node n = doc[key];
    if (!n) {
      if (required) throw DataError(where(key) + "missing (a map_server map needs it)");
      return fallback;
    }
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      throw DataError(where(key) + "cannot read '" + YAML::Dump(n) + "'");
    }
  };
  if (!doc.IsMap()) throw DataError(yaml.string() + ": expected a map_server YAML map");
  const std::string image = get("image", std::string(), true);
  const double resolution = get("resolution", 0.0, true);
  if (!(resolution > 0) || !std::isfinite(resolution))
    throw DataError(where("resolution") + "must be a positive number of metres");
  std::vector<double> origin = get("origin", std::vector<double>{}, true);
  if (origin.size() < 2 || !std::isfinite(origin[0]) || !std::isfinite(origin[1]))
    throw DataError(where("origin") + "expected [x, y, yaw] in metres");
  if (origin.size() > 2 && origin[2] != 0.0)
    throw DataError(where("origin") + "rotated maps (yaw != 0) are not supported");
  const bool negate = get("negate", 0, false) != 0;
  const double occ = get("occupied_thresh", 0.65, false);
  const double fre = get("free_thresh", 0.196, false);
  const std::string mode = get("mode", std::string("trinary"), false);
  if (mode != "trinary" && mode != "scale" && mode != "raw")
    throw DataError(where("mode") + "expected 'trinary', 'scale' or 'raw', got '" + mode + "'");
  const std::filesystem::path img = std::filesystem::path(image).is_absolute()
                                        ? std::filesystem::path(image)
                                        : yaml.parent_path() / image;
  const Pgm p = readPgm(img);
  const GridGeometry g(p.width, p.height, resolution * 100.0,
                       {origin[0] * 100.0, origin[1] * 100.0});
  Grid out(g, kUnknown);
  for (int y = 0; y < p.height; ++y) {
    for (int x = 0; x < p.width; ++x) {
      const int v = p.pixels[static_cast<std::size_t>(y) * p.width + x];
      double prob;
      if (mode == "raw") {
        if (v > 100) continue;  // unknown
        prob = v / 100.0;
      } else {
        prob = negate ? v / 255.0 : (255.0 - v) / 255.0;
      }
      std::int32_t& cell = out(x, p.height - 1 - y);
      cell = prob > occ ? 1 : (prob < fre ? kFree : kUnknown);
    }
  }
  return out;
}

}  // namespace gridfuse
