// A session's outcome as bytes (distributed evaluation): plain native-layout fields behind a
// magic string, read back with every length checked.

#include "gridfuse/eval/outcome_file.hpp"

#include <cstring>
#include <type_traits>

#include "gridfuse/error.hpp"

namespace gridfuse {

namespace {

constexpr std::string_view kMagic = "GRIDFUSE-OUTCOME-2\n";  // 2: held-out measures
constexpr std::uint32_t kByteOrder = 0x01020304;  // reads otherwise on a machine of other order

class Writer {
 public:
  Writer() { put(kByteOrder); }
  template <typename T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void bytes(const void* p, std::size_t n) {
    put<std::uint64_t>(n);
    if (n != 0) out_.append(static_cast<const char*>(p), n);  // an empty vector's data() is null
  }
  void text(const std::string& s) { bytes(s.data(), s.size()); }
  void grid(const Grid& g) {
    put<std::int32_t>(g.rows());
    put<std::int32_t>(g.cols());
    put<double>(g.geometry().cellCm());
    put<double>(g.geometry().origin().x());
    put<double>(g.geometry().origin().y());
    bytes(g.data().data(), sizeof(std::int32_t) * static_cast<std::size_t>(g.data().size()));
  }
  std::string take() { return std::move(out_); }

 private:
  std::string out_{kMagic};
};

class Reader {
 public:
  Reader(std::string_view in, const std::string& what) : in_(in), what_(what) {
    if (!in_.starts_with(kMagic)) fail("not a GridFuse session outcome (or another version)");
    at_ = kMagic.size();
    if (get<std::uint32_t>() != kByteOrder) fail("written on a machine of another byte order");
  }
  template <typename T>
  T get() {
    T v;
    need(sizeof v);
    std::memcpy(&v, in_.data() + at_, sizeof v);
    at_ += sizeof v;
    return v;
  }
  std::size_t count(std::size_t item_size) {
    const auto n = get<std::uint64_t>();
    if (item_size != 0 && n > (in_.size() - at_) / item_size) fail("cut short");
    return static_cast<std::size_t>(n);
  }
  void bytes(void* p, std::size_t n) {
    if (count(1) != n) fail("a field has the wrong size");
    need(n);
    if (n != 0) std::memcpy(p, in_.data() + at_, n);
    at_ += n;
  }
  std::string text() {
    std::string s(count(1), '\0');
    std::memcpy(s.data(), in_.data() + at_, s.size());
    at_ += s.size();
    return s;
  }
  std::vector<std::uint8_t> blob() {
    std::vector<std::uint8_t> b(count(1));
    if (!b.empty()) std::memcpy(b.data(), in_.data() + at_, b.size());
    at_ += b.size();
    return b;
  }
  Grid grid() {
    const auto rows = get<std::int32_t>(), cols = get<std::int32_t>();
    const auto cell = get<double>(), x = get<double>(), y = get<double>();
    if (rows <= 0 || cols <= 0 || !(cell > 0) ||
        static_cast<std::uint64_t>(rows) * static_cast<std::uint64_t>(cols) >
            (in_.size() - at_) / sizeof(std::int32_t)) {
      fail("holds a malformed grid");
    }
    Grid g(GridGeometry(rows, cols, cell, {x, y}));
    bytes(g.data().data(), sizeof(std::int32_t) * static_cast<std::size_t>(g.data().size()));
    return g;
  }
  void end() const {
    if (at_ != in_.size()) fail("has trailing bytes");
  }
  [[noreturn]] void fail(const std::string& why) const { throw DataError(what_ + ": " + why); }

 private:
  void need(std::size_t n) const {
    if (n > in_.size() - at_) fail("cut short");
  }
  std::string_view in_;
  std::string what_;
  std::size_t at_ = 0;
};

}  // namespace

std::string encodeOutcome(const RunOutcome& o) {
  Writer w;
  w.put<std::int32_t>(o.cycles);
  w.put<std::uint64_t>(o.quality.size());
  for (const MapQuality& q : o.quality) w.put(q);
  w.put<std::uint64_t>(o.ls_bin.size());
  for (const auto& b : o.ls_bin) w.bytes(b.data(), b.size());
  w.put<std::uint64_t>(o.fused.size());
  for (const Grid& g : o.fused) w.grid(g);
  w.put<std::uint64_t>(o.sensors.size());
  for (const Grid& g : o.sensors) w.grid(g);
  w.put<std::uint64_t>(o.rows.size());
  for (const auto& rows : o.rows) {
    w.put<std::uint64_t>(rows.size());
    for (const MeasureRow& r : rows) {
      w.put<std::int32_t>(r.cycle);
      w.put<std::int32_t>(r.sensor);
      w.put(r.type1);
      w.put<double>(r.type2);
      w.put<double>(r.report.weight);
      w.put<std::uint64_t>(r.report.values.size());
      for (const auto& [name, v] : r.report.values) {
        w.text(name);
        w.put<double>(v);
      }
    }
  }
  w.put<std::uint64_t>(o.path.size());
  for (const Pose2D& p : o.path) w.put(p);
  w.put<std::uint64_t>(o.sensor_quality.size());
  for (const MapQuality& q : o.sensor_quality) w.put(q);
  w.put<std::uint64_t>(o.blocks.size());
  for (const auto& blocks : o.blocks) {
    w.put<std::uint64_t>(blocks.size());
    for (const BlockSum& b : blocks) w.put(b);
  }
  return w.take();
}

RunOutcome decodeOutcome(std::string_view bytes, const std::string& what) {
  Reader r(bytes, what);
  RunOutcome o;
  o.cycles = r.get<std::int32_t>();
  o.quality.resize(r.count(sizeof(MapQuality)));
  for (MapQuality& q : o.quality) q = r.get<MapQuality>();
  o.ls_bin.resize(r.count(sizeof(std::uint64_t)));
  for (auto& b : o.ls_bin) b = r.blob();
  o.fused.resize(r.count(sizeof(std::int32_t) * 2), Grid(GridGeometry(1, 1, 1.0, {0.0, 0.0})));
  for (Grid& g : o.fused) g = r.grid();
  o.sensors.resize(r.count(sizeof(std::int32_t) * 2), Grid(GridGeometry(1, 1, 1.0, {0.0, 0.0})));
  for (Grid& g : o.sensors) g = r.grid();
  o.rows.resize(r.count(sizeof(std::uint64_t)));
  for (auto& rows : o.rows) {
    rows.resize(r.count(2 * sizeof(std::int32_t) + sizeof(TypeIRates)));
    for (MeasureRow& m : rows) {
      m.cycle = r.get<std::int32_t>();
      m.sensor = r.get<std::int32_t>();
      m.type1 = r.get<TypeIRates>();
      m.type2 = r.get<double>();
      m.report.weight = r.get<double>();
      m.report.values.resize(r.count(sizeof(std::uint64_t) + sizeof(double)));
      for (auto& [name, v] : m.report.values) {
        name = r.text();
        v = r.get<double>();
      }
    }
  }
  o.path.resize(r.count(sizeof(Pose2D)));
  for (Pose2D& p : o.path) p = r.get<Pose2D>();
  o.sensor_quality.resize(r.count(sizeof(MapQuality)));
  for (MapQuality& q : o.sensor_quality) q = r.get<MapQuality>();
  o.blocks.resize(r.count(sizeof(std::uint64_t)));
  for (auto& blocks : o.blocks) {
    blocks.resize(r.count(sizeof(BlockSum)));
    for (BlockSum& b : blocks) b = r.get<BlockSum>();
  }
  r.end();
  return o;
}

}  // namespace gridfuse
