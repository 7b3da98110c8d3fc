#include <mambosim/schema/archive.h>

#include <cmath>

namespace mambosim {

bool Bounds::Contains(double v) const {
  return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
}

}  // namespace mambosim
