// Geodetic <-> local conversion for GNSS fixes: latitude, longitude and height about an origin
// to metres in the project's world frame (x north, y west, z up; firmware/control/types.hpp),
// and back (the SIL plant encodes its fixes with the same functions).
//
// A local tangent plane on the WGS-84 ellipsoid: north = (lat - lat0) * M(lat0), east =
// (lon - lon0) * N(lat0) * cos(lat0), up = h - h0, with the meridian radius of curvature
// M = a (1 - e^2) / (1 - e^2 sin^2 lat)^(3/2) and the prime vertical radius N = a / (1 - e^2
// sin^2 lat)^(1/2) (WGS-84: a = 6378137 m, f = 1/298.257223563). Within 1 km of the origin its
// error against the exact ENU transformation is below a centimetre horizontally (the neglected
// terms are of order d^2 / R); the vertical error is the Earth's curvature, d^2 / (2 R) = 8 cm at
// 1 km, which the estimator's baro offset and GNSS noise cover. Double precision: latitude in
// degrees needs about 1e-9 relative resolution for millimetres, which float cannot hold (the
// Cortex-M7's FPv5-D16 unit computes double in hardware).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace windhover::app {

struct GeodeticOrigin {
  double latitude_deg{0.0};
  double longitude_deg{0.0};
  double height_m{0.0};  // above mean sea level
};

class LocalTangentPlane {
 public:
  LocalTangentPlane() = default;
  explicit LocalTangentPlane(const GeodeticOrigin& origin) { set_origin(origin); }

  void set_origin(const GeodeticOrigin& origin) {
    constexpr double kA_m = 6378137.0;
    constexpr double kF = 1.0 / 298.257223563;
    constexpr double kE2 = kF * (2.0 - kF);
    constexpr double kDegToRad = std::numbers::pi / 180.0;
    origin_ = origin;
    const double lat = origin.latitude_deg * kDegToRad;
    const double s = std::sin(lat);
    const double w = 1.0 - kE2 * s * s;
    meridian_m_per_deg_ = kA_m * (1.0 - kE2) / (w * std::sqrt(w)) * kDegToRad;
    parallel_m_per_deg_ = kA_m / std::sqrt(w) * std::cos(lat) * kDegToRad;
    has_origin_ = true;
  }
  [[nodiscard]] bool has_origin() const { return has_origin_; }
  [[nodiscard]] const GeodeticOrigin& origin() const { return origin_; }

  // World frame (x north, y west, z up) from latitude, longitude (deg) and height (m).
  [[nodiscard]] std::array<double, 3> to_local(double latitude_deg, double longitude_deg, double height_m) const {
    const double north = (latitude_deg - origin_.latitude_deg) * meridian_m_per_deg_;
    const double east = (longitude_deg - origin_.longitude_deg) * parallel_m_per_deg_;
    return {north, -east, height_m - origin_.height_m};
  }
  // The inverse: latitude, longitude (deg) and height (m) of a world-frame point.
  [[nodiscard]] std::array<double, 3> to_geodetic(const std::array<double, 3>& local_m) const {
    return {origin_.latitude_deg + local_m[0] / meridian_m_per_deg_,
            origin_.longitude_deg - local_m[1] / parallel_m_per_deg_, origin_.height_m + local_m[2]};
  }

 private:
  GeodeticOrigin origin_{};
  double meridian_m_per_deg_{111'000.0};
  double parallel_m_per_deg_{111'000.0};
  bool has_origin_{false};
};

}  // namespace windhover::app
