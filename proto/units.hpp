// Wire units to SI and back: the only place in gaitswarm where degrees meet radians.
// rcssserver3d writes joint angles (HJ), gyro rates (GYR), polar angles (See), headings (myorien,
// beam, trainer move) and hear directions in degrees; every value inside gaitswarm is in radians.
#pragma once

#include <numbers>

namespace gs::proto {

/// Converts an angle (or an angular rate) from degrees to radians.
/// @param deg the wire value in degrees (or deg/s).
/// @returns the same quantity in radians (or rad/s); -0.0 stays -0.0.
[[nodiscard]] constexpr double deg_to_rad(double deg) noexcept { return deg * (std::numbers::pi / 180.0); }

/// Converts an angle (or an angular rate) from radians to degrees, for writing on the wire.
/// @param rad the value in radians (or rad/s).
/// @returns the same quantity in degrees (or deg/s); -0.0 stays -0.0.
[[nodiscard]] constexpr double rad_to_deg(double rad) noexcept { return rad * (180.0 / std::numbers::pi); }

}  // namespace gs::proto
