#include "gridfuse/io/atomic_file.hpp"

#include <unistd.h>

#include <fstream>
#include <iterator>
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
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw DataError(path.string() + ": cannot read " + what);
  return text;
}

void copyFileAtomic(const fs::path& from, const fs::path& to) {
  writeFileAtomic(to, readWholeFile(from));
}

}  // namespace gridfuse
