// Angle units of what people write (configs, command lines, logs): degrees, where every value
// inside gaitswarm is in radians. The wire's degrees are converted in proto/units.hpp only.
#pragma once

#include <numbers>

namespace gs::units {

/// One degree in radians: `30.0 * units::deg` is 30 degrees as the code keeps it.
inline constexpr double deg = std::numbers::pi / 180.0;

/// Degrees per radian: `angle * units::per_rad` is the angle in degrees, for what is printed or
/// written for people.
inline constexpr double per_rad = 180.0 / std::numbers::pi;

}  // namespace gs::units
