#include "gridfuse/world/world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>

namespace gridfuse {

namespace {

Rgb parseRgb(const ConfigNode& n) {
  if (!n.isSequence() || n.size() != 3) n.fail("expected [r, g, b]");
  Rgb c{};
  for (std::size_t i = 0; i < 3; ++i) {
    const int v = n[i].as<int>();
    if (v < 0 || v > 255) n[i].fail("colour components are 0..255");
    c[i] = static_cast<std::uint8_t>(v);
  }
  return c;
}

std::array<double, 2> parseRange(const ConfigNode& n) {
  if (!n.isSequence() || n.size() != 2) n.fail("expected [min, max]");
  const double lo = n[0].as<double>(), hi = n[1].as<double>();
  if (hi < lo) n.fail("expected min <= max");
  return {lo, hi};
}

// Round half away from zero (algorithms.md §7).
long roundAway(double v) {
  return static_cast<long>(v < 0 ? -std::floor(-v + 0.5) : std::floor(v + 0.5));
}

}  // namespace

constexpr int kMaxDecoys = 100000;                              // per population
constexpr std::int64_t kMaxTruthCells = std::int64_t{1} << 24;  // 4096 x 4096
constexpr double kMaxTruthSamples = 1e8;                        // about a second of truthMap

World parseWorld(const ConfigNode& root) {
  World w;
  w.file = root.file();
  root.expectMap({"floor", "cylinders", "decoys", "truth", "lighting"});
  const ConfigNode floor = root.requireChild("floor");
  floor.expectMap({"length_cm", "width_cm", "colour", "texture_sigma"});
  w.length_cm = floor.require<double>("length_cm");
  w.width_cm = floor.require<double>("width_cm");
  if (w.length_cm <= 0) floor["length_cm"].fail("must be positive");
  if (w.width_cm <= 0) floor["width_cm"].fail("must be positive");
  if (floor["colour"].defined()) w.floor_colour = parseRgb(floor["colour"]);
  w.floor_texture_sigma = floor.get<double>("texture_sigma", w.floor_texture_sigma);

  const ConfigNode cyl = root["cylinders"];
  cyl.expectSequence();
  for (std::size_t i = 0; i < cyl.size(); ++i) {
    const ConfigNode c = cyl[i];
    c.expectMap({"x_cm", "y_from_right_cm", "diameter_cm", "height_cm", "colour"});
    Cylinder k;
    k.x_cm = c.require<double>("x_cm");
    // algorithms.md §7 gives Y from the right edge (the column-0 edge); store Y from the centre
    // line.
    k.y_cm = c.require<double>("y_from_right_cm") - w.width_cm / 2;
    k.diameter_cm = c.get<double>("diameter_cm", k.diameter_cm);
    k.height_cm = c.get<double>("height_cm", k.height_cm);
    if (k.diameter_cm <= 0) c["diameter_cm"].fail("must be positive");
    if (c["colour"].defined()) k.colour = parseRgb(c["colour"]);
    w.cylinders.push_back(k);
  }

  const ConfigNode dec = root["decoys"];
  dec.expectSequence();
  for (std::size_t i = 0; i < dec.size(); ++i) {
    const ConfigNode d = dec[i];
    d.expectMap({"name", "count", "size_cm", "colour", "region"});
    DecoyPopulation p;
    p.name = d.require<std::string>("name");
    p.count = d.require<int>("count");
    if (p.count < 0 || p.count > kMaxDecoys) {
      d["count"].fail("must be within 0 to " + std::to_string(kMaxDecoys));
    }
    p.size_cm = parseRange(d.requireChild("size_cm"));
    if (p.size_cm[0] <= 0) d["size_cm"].fail("sizes must be positive");
    if (d["colour"].defined()) p.colour = parseRgb(d["colour"]);
    const ConfigNode r = d.requireChild("region");
    r.expectMap({"x_cm", "y_from_right_cm"});
    p.x_cm = parseRange(r.requireChild("x_cm"));
    const auto yr = parseRange(r.requireChild("y_from_right_cm"));
    p.y_cm = {yr[0] - w.width_cm / 2, yr[1] - w.width_cm / 2};
    w.decoys.push_back(p);
  }

  const ConfigNode t = root["truth"];
  if (t.defined()) {
    t.expectMap({"rows", "cols", "cell_cm", "radius_cm", "radius_step_cm", "angle_step_deg"});
    w.truth.rows = t.get<int>("rows", w.truth.rows);
    w.truth.cols = t.get<int>("cols", w.truth.cols);
    w.truth.cell_cm = t.get<double>("cell_cm", w.truth.cell_cm);
    w.truth.radius_cm = t.get<double>("radius_cm", w.truth.radius_cm);
    w.truth.radius_step_cm = t.get<double>("radius_step_cm", w.truth.radius_step_cm);
    w.truth.angle_step_deg = t.get<double>("angle_step_deg", w.truth.angle_step_deg);
    if (w.truth.rows <= 0 || w.truth.cols <= 0) t.fail("rows and cols must be positive");
    if (w.truth.cell_cm <= 0 || w.truth.radius_step_cm <= 0 || w.truth.angle_step_deg <= 0) {
      t.fail("cell_cm, radius_step_cm and angle_step_deg must be positive");
    }
    if (w.truth.radius_cm < 0) t["radius_cm"].fail("must be >= 0");
    if (std::int64_t{w.truth.rows} * w.truth.cols > kMaxTruthCells) {
      t.fail("rows x cols is more than " + std::to_string(kMaxTruthCells) + " cells");
    }
    const double samples = (w.truth.radius_cm / w.truth.radius_step_cm + 1) *
                           (360.0 / w.truth.angle_step_deg + 1) *
                           static_cast<double>(std::max<std::size_t>(1, w.cylinders.size()));
    if (!(samples <= kMaxTruthSamples)) {
      t.fail("radius_cm / radius_step_cm x 360 / angle_step_deg x cylinders asks for " +
             std::to_string(samples) + " samples; at most " +
             std::to_string(static_cast<long>(kMaxTruthSamples)));
    }
  }
  const ConfigNode l = root["lighting"];
  if (l.defined()) {
    l.expectMap({"ambient", "spot", "falloff_cm", "lights_off_gain", "lights_off_from_cycle"});
    w.lighting.ambient = l.get<double>("ambient", w.lighting.ambient);
    w.lighting.spot = l.get<double>("spot", w.lighting.spot);
    w.lighting.falloff_cm = l.get<double>("falloff_cm", w.lighting.falloff_cm);
    w.lighting.off_gain = l.get<double>("lights_off_gain", w.lighting.off_gain);
    w.lighting.lights_off_from_cycle = l.get<int>("lights_off_from_cycle", -1);
    if (w.lighting.falloff_cm <= 0) l["falloff_cm"].fail("must be positive");
  }
  return w;
}

World loadWorld(const std::filesystem::path& file) {
  return parseWorld(ConfigNode::loadFile(file));
}

std::vector<Decoy> drawDecoys(const World& world, std::uint64_t seed) {
  std::mt19937_64 rng(seed ^ 0xD3C0D3C0D3C0ULL);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Decoy> out;
  for (const DecoyPopulation& p : world.decoys) {
    for (int n = 0; n < p.count; ++n) {
      // Rejection sampling keeps decoys off the cylinder footprints (bounded attempts).
      for (int attempt = 0; attempt < 1000; ++attempt) {
        Decoy d;
        d.population = p.name;
        d.colour = p.colour;
        d.size_cm = p.size_cm[0] + unit(rng) * (p.size_cm[1] - p.size_cm[0]);
        d.x_cm = p.x_cm[0] + unit(rng) * (p.x_cm[1] - p.x_cm[0]);
        d.y_cm = p.y_cm[0] + unit(rng) * (p.y_cm[1] - p.y_cm[0]);
        d.yaw = unit(rng) * M_PI / 2;
        bool clear = true;
        for (const Cylinder& c : world.cylinders) {
          clear = clear && std::hypot(d.x_cm - c.x_cm, d.y_cm - c.y_cm) >
                               c.diameter_cm / 2 + d.size_cm * 0.7072;
        }
        if (clear) {
          out.push_back(d);
          break;
        }
      }
    }
  }
  return out;
}

Grid truthMap(const World& world) {
  const TruthSpec& t = world.truth;
  Grid g(GridGeometry(t.rows, t.cols, t.cell_cm, {0.0, -world.width_cm / 2}));
  const int n_r = static_cast<int>(std::floor(t.radius_cm / t.radius_step_cm + 1e-9));
  const int n_a = static_cast<int>(std::floor(360.0 / t.angle_step_deg + 1e-9));
  for (const Cylinder& c : world.cylinders) {
    const double yr = c.y_cm + world.width_cm / 2;  // from the column-0 edge
    for (int k = 1; k <= n_r; ++k) {
      const double rho = k * t.radius_step_cm;
      for (int a = 0; a <= n_a; ++a) {
        const double th = a * t.angle_step_deg * M_PI / 180.0;
        const long i = roundAway((c.x_cm + rho * std::cos(th)) / t.cell_cm) - 1;
        const long j = roundAway((yr + rho * std::sin(th)) / t.cell_cm) - 1;
        if (i >= 0 && i < t.rows && j >= 0 && j < t.cols)
          g(static_cast<int>(i), static_cast<int>(j)) = 1;
      }
    }
  }
  return g;
}

}  // namespace gridfuse
