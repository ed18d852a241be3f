#include "gridfuse/world/camera_calibration.hpp"

namespace gridfuse {

CameraCalibration parseCameraCalibration(const ConfigNode& cal) {
  CameraCalibration c;
  if (!cal.defined()) return c;
  cal.expectMap({"x_poly", "lateral_gain", "lateral_col0", "lateral_row0", "lateral_offset"});
  if (cal["x_poly"].defined()) {
    const ConfigNode poly = cal["x_poly"];
    if (!poly.isSequence() || poly.size() == 0)
      poly.fail("expected a list of coefficients c0, c1, ...");
    c.x_poly.clear();
    for (std::size_t i = 0; i < poly.size(); ++i) c.x_poly.push_back(poly[i].as<double>());
  }
  c.lateral_gain = cal.get<double>("lateral_gain", c.lateral_gain);
  c.lateral_col0 = cal.get<double>("lateral_col0", c.lateral_col0);
  c.lateral_row0 = cal.get<double>("lateral_row0", c.lateral_row0);
  c.lateral_offset = cal.get<double>("lateral_offset", c.lateral_offset);
  return c;
}

}  // namespace gridfuse
