#include "gridfuse/io/atomic_file.hpp"

#include <unistd.h>

#include <fstream>
#include <system_error>

#include "gridfuse/error.hpp"

namespace gridfuse {

namespace fs = std::filesystem;

void writeFileAtomic(const fs::path& path, const std::string& content) {
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  if (ec) throw Error("cannot create folder " + path.parent_path().string() + ": " + ec.message());
  fs::path tmp = path;
  tmp += ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error("cannot write " + tmp.string());
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      throw Error("cannot write " + tmp.string() + " (disk full?)");
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error("cannot rename " + tmp.string() + " to " + path.string());
  }
}

void checkReadableFile(const fs::path& path, const std::string& what) {
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (!fs::exists(st)) throw DataError(path.string() + ": " + what + " not found");
  if (fs::is_directory(st))
    throw DataError(path.string() + ": expected a " + what + ", found a folder");
  // Pipes (`<(...)`, /dev/stdin) are read like files; block devices and sockets are not.
  if (!fs::is_regular_file(st) && !fs::is_fifo(st) && !fs::is_character_file(st)) {
    throw DataError(path.string() + ": expected a " + what + ", found a special file");
  }
}

std::string readWholeFile(const fs::path& path, const std::string& what) {
  checkReadableFile(path, what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(path.string() + ": cannot open " + what);
  // Read at once into a string of the file's size; then whatever the size did not tell (a file
  // still being written, one whose size is not known).
  std::string text;
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > 0) {
    text.resize(static_cast<std::size_t>(size));
    in.read(text.data(), static_cast<std::streamsize>(size));
    text.resize(static_cast<std::size_t>(in.gcount()));
  }
  char more[1 << 16];
  while (in.read(more, sizeof more) || in.gcount() > 0) {
    text.append(more, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw DataError(path.string() + ": cannot read " + what);
  return text;
}

void copyFileAtomic(const fs::path& from, const fs::path& to) {
  writeFileAtomic(to, readWholeFile(from));
}

}  // namespace gridfuse
