#include "gridfuse/report/png.hpp"

#include <png.h>

#include <cstring>

#include "gridfuse/error.hpp"

namespace gridfuse::report {

namespace {

// libpng reports errors through a callback that must not return. Throwing from it instead of
// longjmp keeps C++ objects' destructors running; it unwinds through libpng's frames, which have
// unwind tables (the x86-64 ABI default), and the libpng structures are destroyed right after.
[[noreturn]] void onError(png_structp, png_const_charp message) {
  throw Error(std::string("PNG: ") + message);
}
void onWarning(png_structp, png_const_charp) {}

void appendBytes(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), length);
}
void noFlush(png_structp) {}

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
  std::string out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, onError, onWarning);
  if (png == nullptr) throw Error("PNG: libpng could not start");
  png_infop info = png_create_info_struct(png);
  try {
    if (info == nullptr) png_error(png, "out of memory");
    png_set_write_fn(png, &out, appendBytes, noFlush);
    // Level 3 with the "up" filter: maps are mostly runs of one colour and shrink by two orders
    // of magnitude; on the Intel replay's pictures level 3 compresses 2.5x faster than level 6
    // for 3.6 % more bytes (docs/performance.md). The bytes depend only on the pixels and
    // libpng/zlib's versions.
    png_set_compression_level(png, 3);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
    png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
                 PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    const std::size_t stride = static_cast<std::size_t>(width) * 3;
    for (int y = 0; y < height; ++y) {
      // libpng's API is not const-correct; it only reads the row.
      png_write_row(png, const_cast<png_bytep>(rgb.data() + static_cast<std::size_t>(y) * stride));
    }
    png_write_end(png, nullptr);
  } catch (...) {
    png_destroy_write_struct(&png, &info);
    throw;
  }
  png_destroy_write_struct(&png, &info);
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
