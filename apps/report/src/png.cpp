#include "gridfuse/report/png.hpp"

#include <libdeflate.h>
#include <png.h>

#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "gridfuse/error.hpp"

namespace gridfuse::report {

namespace {

// Decoding is libpng's. It reports errors through a callback that must not return. Throwing from it
// instead of longjmp keeps C++ objects' destructors running; it unwinds through libpng's frames,
// which have unwind tables (the x86-64 ABI default), and the libpng structures are destroyed right
// after.
[[noreturn]] void onError(png_structp, png_const_charp message) {
  throw Error(std::string("PNG: ") + message);
}
void onWarning(png_structp, png_const_charp) {}

struct Reader {
  const std::string* in;
  std::size_t at = 0;
};
void readBytes(png_structp png, png_bytep data, png_size_t length) {
  auto* r = static_cast<Reader*>(png_get_io_ptr(png));
  if (r->in->size() - r->at < length) png_error(png, "the file ends inside the image");
  std::memcpy(data, r->in->data() + r->at, length);
  r->at += length;
}

}  // namespace

std::string encodePng(int width, int height, const std::vector<std::uint8_t>& rgb) {
  if (width <= 0 || height <= 0 ||
      rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3) {
    throw Error("PNG: " + std::to_string(rgb.size()) + " bytes are not a " + std::to_string(width) +
                " x " + std::to_string(height) + " RGB image");
  }
  // The scanlines, each with the "up" filter (every byte minus the one above it; the first row's
  // are the pixels themselves): maps are mostly runs of one colour and shrink by two orders of
  // magnitude. One zlib stream of them, by libdeflate at level 2: 1.7-2.1x as fast as zlib at
  // level 3 on the Intel replay's pictures, and the reference runs' pictures take 19 % fewer
  // bytes (docs/performance.md). The bytes depend only on the pixels and libdeflate's version.
  const std::size_t stride = static_cast<std::size_t>(width) * 3;
  // Buffers left uninitialised: every byte is written before it is read.
  const std::size_t lines_size = (stride + 1) * static_cast<std::size_t>(height);
  const auto lines = std::make_unique_for_overwrite<std::uint8_t[]>(lines_size);
  for (std::size_t y = 0; y < static_cast<std::size_t>(height); ++y) {
    std::uint8_t* const out = lines.get() + y * (stride + 1);
    const std::uint8_t* const row = rgb.data() + y * stride;
    out[0] = 2;  // up
    if (y == 0) {
      std::memcpy(out + 1, row, stride);
      continue;
    }
    const std::uint8_t* const above = row - stride;
    for (std::size_t x = 0; x < stride; ++x)
      out[1 + x] = static_cast<std::uint8_t>(row[x] - above[x]);
  }
  const std::unique_ptr<libdeflate_compressor, decltype(&libdeflate_free_compressor)> compressor(
      libdeflate_alloc_compressor(2), libdeflate_free_compressor);
  if (!compressor) throw Error("PNG: libdeflate could not start");
  const std::size_t z_bound = libdeflate_zlib_compress_bound(compressor.get(), lines_size);
  const auto z = std::make_unique_for_overwrite<std::uint8_t[]>(z_bound);
  const std::size_t z_size =
      libdeflate_zlib_compress(compressor.get(), lines.get(), lines_size, z.get(), z_bound);
  if (z_size == 0 || z_size > 0x7fffffffU) throw Error("PNG: the image does not compress");
  std::string out("\x89PNG\r\n\x1a\n", 8);
  const auto be32 = [](std::string& s, std::uint32_t v) {
    for (const int shift : {24, 16, 8, 0}) s.push_back(static_cast<char>((v >> shift) & 0xffU));
  };
  // A chunk: its length, type and data, and the CRC-32 of type and data.
  const auto chunk = [&](const char* type, const std::uint8_t* data, std::size_t size) {
    be32(out, static_cast<std::uint32_t>(size));
    const std::size_t at = out.size();
    out.append(type, 4);
    if (size > 0) out.append(reinterpret_cast<const char*>(data), size);
    be32(out, libdeflate_crc32(0, out.data() + at, size + 4));
  };
  std::string header;
  be32(header, static_cast<std::uint32_t>(width));
  be32(header, static_cast<std::uint32_t>(height));
  header += std::string("\x08\x02\x00\x00\x00", 5);  // 8-bit RGB, deflate, filters, no interlace
  chunk("IHDR", reinterpret_cast<const std::uint8_t*>(header.data()), header.size());
  chunk("IDAT", z.get(), z_size);
  chunk("IEND", nullptr, 0);
  return out;
}

Image decodePng(const std::string& bytes) {
  if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) != 0)
    throw Error("PNG: not a PNG file");
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, onError, onWarning);
  if (png == nullptr) throw Error("PNG: libpng could not start");
  png_infop info = png_create_info_struct(png);
  Image image;
  try {
    if (info == nullptr) png_error(png, "out of memory");
    Reader reader{&bytes};
    png_set_read_fn(png, &reader, readBytes);
    png_set_user_limits(png, 1U << 15, 1U << 15);
    png_read_info(png, info);
    // Whatever the file holds, deliver 8-bit RGB.
    png_set_expand(png);
    png_set_strip_16(png);
    png_set_strip_alpha(png);
    png_set_gray_to_rgb(png);
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    image.width = static_cast<int>(png_get_image_width(png, info));
    image.height = static_cast<int>(png_get_image_height(png, info));
    const std::size_t stride = png_get_rowbytes(png, info);
    if (stride != static_cast<std::size_t>(image.width) * 3) png_error(png, "unexpected row size");
    image.rgb.resize(stride * static_cast<std::size_t>(image.height));
    std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
    for (std::size_t y = 0; y < rows.size(); ++y) rows[y] = image.rgb.data() + y * stride;
    png_read_image(png, rows.data());
    png_read_end(png, nullptr);
  } catch (...) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw;
  }
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
}

}  // namespace gridfuse::report
