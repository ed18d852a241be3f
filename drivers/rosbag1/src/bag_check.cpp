#include "bag_check.hpp"

#include <cstdint>
#include <cstring>
#include <gridfuse/error.hpp>
#include <gridfuse/io/atomic_file.hpp>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace gridfuse::drivers {

namespace {

constexpr std::string_view kMagic = "#ROSBAG V2.0\n";
enum Op : std::uint8_t {
  kMessage = 0x02,
  kBagHeader = 0x03,
  kIndex = 0x04,
  kChunk = 0x05,
  kChunkInfo = 0x06,
  kConnection = 0x07
};

struct Record {
  std::size_t at = 0;  ///< offset of the record
  std::map<std::string, std::string_view> fields;
  std::string_view data;
  std::size_t end = 0;  ///< offset after the record
};

class BagChecker {
 public:
  BagChecker(std::string name, std::string_view bytes) : name_(std::move(name)), b_(bytes) {}

  void run() {
    if (b_.substr(0, kMagic.size()) != kMagic) fail(0, "not a ROS bag version 2.0 (no magic line)");
    std::size_t pos = kMagic.size();
    std::optional<std::uint64_t> index_pos;
    std::map<std::size_t, std::uint32_t> chunks;  // offset → uncompressed size, or 0 (compressed)
    std::optional<std::uint32_t> last_chunk;      // size of the chunk the index records follow
    std::vector<Record> infos;
    while (pos < b_.size()) {
      const Record r = record(b_, pos, pos);
      const std::uint8_t op = opOf(r);
      if (op == kBagHeader) {
        index_pos = u64(r, "index_pos");
        conn_count_ = u32(r, "conn_count");
        (void)u32(r, "chunk_count");
      } else if (op == kChunk) {
        const std::uint32_t size = checkChunk(r);
        chunks[r.at] = size;
        last_chunk = size != 0 ? std::optional(size) : std::nullopt;
      } else if (op == kConnection) {
        connection(r);
      } else if (op == kChunkInfo) {
        infos.push_back(r);
      } else if (op == kIndex) {
        index(r, last_chunk);
      } else if (op != kMessage) {
        fail(r.at, "unknown record op " + std::to_string(op));
      }
      starts_.insert(r.at);
      pos = r.end;
    }
    if (!index_pos) fail(kMagic.size(), "no bag header record");
    if (*index_pos != 0 && !starts_.count(*index_pos)) {
      fail(kMagic.size(), "index_pos " + std::to_string(*index_pos) + " is not a record");
    }
    for (const Record& r : infos) {
      (void)u32(r, "ver");
      const std::uint64_t at = u64(r, "chunk_pos");
      (void)u64(r, "start_time");
      (void)u64(r, "end_time");
      const std::uint32_t count = u32(r, "count");
      if (!chunks.count(at)) fail(r.at, "chunk_pos " + std::to_string(at) + " is not a chunk");
      if (r.data.size() != std::uint64_t{count} * 8) fail(r.at, "chunk info count and size differ");
      for (std::uint32_t k = 0; k < count; ++k) checkConn(r.at, le32(r.data, 8 * k));
    }
  }

 private:
  [[noreturn]] void fail(std::size_t at, const std::string& why) const {
    throw DataError(name_ + ": byte " + std::to_string(at) + ": damaged bag: " + why);
  }

  static std::uint32_t le32(std::string_view s, std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, s.data() + at, 4);
    return v;
  }

  // A record of `buf` at `pos` (`base`: its offset in the file, for messages).
  Record record(std::string_view buf, std::size_t pos, std::size_t base) const {
    Record r;
    r.at = base;
    const auto need = [&](std::size_t n, const char* what) {
      if (buf.size() - pos < n) fail(base, std::string(what) + " runs past the end");
    };
    need(4, "header length");
    const std::uint32_t hlen = le32(buf, pos);
    need(4 + std::uint64_t{hlen} + 4, "record header");
    std::string_view header = buf.substr(pos + 4, hlen);
    const std::uint32_t dlen = le32(buf, pos + 4 + hlen);
    need(8 + std::uint64_t{hlen} + dlen, "record data");
    r.data = buf.substr(pos + 8 + hlen, dlen);
    r.end = base + 8 + std::size_t{hlen} + dlen;
    while (!header.empty()) {
      if (header.size() < 4) fail(base, "truncated header field");
      const std::uint32_t flen = le32(header, 0);
      if (header.size() - 4 < flen) fail(base, "header field runs past the header");
      const std::string_view field = header.substr(4, flen);
      const auto eq = field.find('=');
      if (eq == std::string_view::npos || eq == 0) fail(base, "header field without a name");
      r.fields[std::string(field.substr(0, eq))] = field.substr(eq + 1);
      header.remove_prefix(4 + flen);
    }
    return r;
  }

  std::string_view field(const Record& r, const char* name, std::size_t size) const {
    const auto it = r.fields.find(name);
    if (it == r.fields.end()) fail(r.at, std::string("missing header field '") + name + "'");
    if (size != 0 && it->second.size() != size) {
      fail(r.at, std::string("header field '") + name + "' has " +
                     std::to_string(it->second.size()) + " bytes, expected " +
                     std::to_string(size));
    }
    return it->second;
  }
  std::uint8_t opOf(const Record& r) const {
    return static_cast<std::uint8_t>(field(r, "op", 1)[0]);
  }
  std::uint32_t u32(const Record& r, const char* name) const { return le32(field(r, name, 4), 0); }
  std::uint64_t u64(const Record& r, const char* name) const {
    std::uint64_t v = 0;
    std::memcpy(&v, field(r, name, 8).data(), 8);
    return v;
  }

  void checkConn(std::size_t at, std::uint32_t conn) const {
    if (conn_count_ && conn >= *conn_count_) {
      fail(at, "connection " + std::to_string(conn) + " beyond conn_count " +
                   std::to_string(*conn_count_));
    }
  }

  void connection(const Record& r) const {
    checkConn(r.at, u32(r, "conn"));
    (void)field(r, "topic", 0);
    std::size_t pos = 0;  // the data is a header of fields too
    while (pos < r.data.size()) {
      if (r.data.size() - pos < 4 || r.data.size() - pos - 4 < le32(r.data, pos)) {
        fail(r.at, "connection header field runs past the record");
      }
      pos += 4 + le32(r.data, pos);
    }
  }

  // An index record; `chunk_size` bounds its offsets when the chunk before it is uncompressed.
  void index(const Record& r, std::optional<std::uint32_t> chunk_size) const {
    if (u32(r, "ver") != 1) fail(r.at, "index record version is not 1");
    checkConn(r.at, u32(r, "conn"));
    const std::uint32_t count = u32(r, "count");
    if (r.data.size() != std::uint64_t{count} * 12) fail(r.at, "index count and size differ");
    if (!chunk_size) return;
    for (std::uint32_t k = 0; k < count; ++k) {
      if (le32(r.data, 12 * k + 8) >= *chunk_size) fail(r.at, "index offset beyond its chunk");
    }
  }

  // Returns the uncompressed size of an uncompressed chunk (after checking its records), else 0.
  std::uint32_t checkChunk(const Record& r) const {
    const std::string_view compression = field(r, "compression", 0);
    const std::uint32_t size = u32(r, "size");
    if (compression == "bz2" || compression == "lz4") return 0;
    if (compression != "none") fail(r.at, "unknown compression '" + std::string(compression) + "'");
    if (r.data.size() != size) fail(r.at, "uncompressed chunk size differs from its data");
    const std::size_t base = r.end - r.data.size();
    for (std::size_t pos = 0; pos < r.data.size();) {
      const Record m = record(r.data, pos, base + pos);
      const std::uint8_t op = opOf(m);
      if (op == kMessage) {
        checkConn(m.at, u32(m, "conn"));
        (void)u64(m, "time");
      } else if (op == kConnection) {
        connection(m);
      } else {
        fail(m.at, "record op " + std::to_string(op) + " inside a chunk");
      }
      pos = m.end - base;
    }
    return size;
  }

  std::string name_;
  std::string_view b_;
  std::optional<std::uint32_t> conn_count_;
  std::set<std::size_t> starts_;
};

}  // namespace

void checkBagStructure(const std::filesystem::path& file) {
  const std::string bytes = readWholeFile(file, "bag file");
  BagChecker(file.string(), bytes).run();
}

}  // namespace gridfuse::drivers
