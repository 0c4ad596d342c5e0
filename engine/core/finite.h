// Range checks for numbers read as double and stored as float or int. Converting a double
// outside the target's range is undefined behaviour (and 1e39 becomes inf as a float), so
// every loader checks with these before the cast, and reports the value by name.
#pragma once

#include <cmath>
#include <limits>

namespace strata {

/// True when v is finite and a float holds it (|v| <= FLT_MAX).
inline bool fitsFloat(double v) {
  return std::isfinite(v) && std::abs(v) <= static_cast<double>(std::numeric_limits<float>::max());
}

/// True when v is finite and an int holds it after truncation.
inline bool fitsInt(double v) {
  return std::isfinite(v) && v > static_cast<double>(std::numeric_limits<int>::min()) - 1.0 &&
         v < static_cast<double>(std::numeric_limits<int>::max()) + 1.0;
}

}  // namespace strata
