// The command-line form of a GNSS origin, LAT,LON,ALT (degrees north, degrees east, metres above
// mean sea level), shared by windhover-fc and windhover-plant so that both read it alike.
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>

#include "firmware/app/gnss_local.hpp"

namespace windhover::hal::posix {

struct GeodeticOriginOption {
  std::optional<app::GeodeticOrigin> origin;
  std::string error;  // when origin is empty: what was wrong and the expected form
};

[[nodiscard]] inline GeodeticOriginOption parse_geodetic_origin(const std::string& option, const std::string& text) {
  GeodeticOriginOption r;
  double v[3] = {0.0, 0.0, 0.0};
  const char* p = text.c_str();
  for (int i = 0; i < 3; ++i) {
    char* end = nullptr;
    errno = 0;
    v[i] = std::strtod(p, &end);
    const char want = i < 2 ? ',' : '\0';
    if (end == p || errno == ERANGE || !std::isfinite(v[i]) || *end != want) {
      r.error = option;
      r.error +=
          " expects LAT,LON,ALT (degrees north, degrees east, metres above sea level, e.g. "
          "47.397742,8.545594,488), got '";
      r.error += text;
      r.error += "'";
      return r;
    }
    p = end + 1;
  }
  if (std::fabs(v[0]) > 89.0 || std::fabs(v[1]) > 180.0 || v[2] < -500.0 || v[2] > 9000.0) {
    r.error = option + " = '" + text +
              "': latitude must be within [-89, 89] deg, longitude [-180, 180] deg, "
              "altitude [-500, 9000] m";
    return r;
  }
  r.origin = app::GeodeticOrigin{v[0], v[1], v[2]};
  return r;
}

}  // namespace windhover::hal::posix
