#include "gridfuse/io/atomic_file.hpp"

#include <unistd.h>

#include <fstream>
#include <system_error>
#include <utility>

#include "gridfuse/error.hpp"

namespace gridfuse {

namespace fs = std::filesystem;

AtomicFileWriter::AtomicFileWriter(fs::path path) : path_(std::move(path)) {
  std::error_code ec;
  if (path_.has_parent_path()) fs::create_directories(path_.parent_path(), ec);
  if (ec) throw Error("cannot create folder " + path_.parent_path().string() + ": " + ec.message());
  tmp_ = path_;
  tmp_ += ".tmp." + std::to_string(::getpid());
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw Error("cannot write " + tmp_.string());
}

AtomicFileWriter::~AtomicFileWriter() {
  if (committed_) return;
  out_.close();
  std::error_code ec;
  fs::remove(tmp_, ec);
}

void AtomicFileWriter::write(std::string_view bytes) {
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out_) throw Error("cannot write " + tmp_.string() + " (disk full?)");
}

void AtomicFileWriter::commit() {
  out_.flush();
  out_.close();
  if (!out_) throw Error("cannot write " + tmp_.string() + " (disk full?)");
  std::error_code ec;
  fs::rename(tmp_, path_, ec);
  if (ec) throw Error("cannot rename " + tmp_.string() + " to " + path_.string());
  committed_ = true;
}

void writeFileAtomic(const fs::path& path, const std::string& content) {
  AtomicFileWriter out(path);
  out.write(content);
  out.commit();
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
