#include <mambosim/schema/archive.h>

#include <cmath>

namespace mambosim {

bool Bounds::Contains(double v) const {
  return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
}

double DegreesOf(double radians) {
  double up = radians / kRadiansPerDegree, down = up;
  for (int i = 0; i < 8; ++i) {
    if (up * kRadiansPerDegree == radians) return up;
    if (down * kRadiansPerDegree == radians) return down;
    up = std::nextafter(up, std::numeric_limits<double>::infinity());
    down = std::nextafter(down, -std::numeric_limits<double>::infinity());
  }
  return radians / kRadiansPerDegree;
}

}  // namespace mambosim
