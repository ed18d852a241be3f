#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace gridfuse::report {

/// An 8-bit RGB image, row-major, top row first.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< width × height × 3 bytes
};

/// Encodes an 8-bit RGB image (row-major, top row first) as a compressed PNG (libdeflate).
/// @throws Error if `rgb` does not hold width × height pixels.
[[nodiscard]] std::string encodePng(int width, int height, const std::vector<std::uint8_t>& rgb);

/// Decodes any PNG (grey, palette, 16-bit, alpha, interlaced) into 8-bit RGB, alpha dropped.
/// @throws Error for data that is not a PNG or is damaged.
[[nodiscard]] Image decodePng(const std::string& bytes);

}  // namespace gridfuse::report
