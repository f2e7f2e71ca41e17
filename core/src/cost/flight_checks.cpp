#include "uavplan/cost/flight_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace uavplan::cost {

namespace {

// A segment longer than this many samples is checked at this many: the
// mission limits keep real segments far below it (50 km / 0.25 m = 2e5), so
// it only bounds the time a hostile path can take.
constexpr double kMaxSamplesPerSegment = 4e6;

std::string metres(double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%.2f m", v);
  return text;
}

}  // namespace

FlightChecks check_flight(const world::Area& area, const world::Terrain& terrain, const mission::AltitudeBand& band,
                          const Path& path) {
  FlightChecks out;
  const geometry::Polygon outline = area.outline();
  bool terrain_reported = false, band_reported = false, area_reported = false;
  for (std::size_t j = 0; j + 1 < path.size() || (j == 0 && path.size() == 1); ++j) {
    const Vec3& a = path[j];
    const Vec3& b = path.size() == 1 ? path[0] : path[j + 1];
    const double length = (b - a).norm();
    const double steps = std::min(std::ceil(length / kFlightCheckSpacingM), kMaxSamplesPerSegment);
    const auto count = static_cast<std::size_t>(std::isfinite(steps) ? steps : kMaxSamplesPerSegment);
    for (std::size_t i = 0; i <= count; ++i) {
      const Vec3 p = count == 0 ? a : Vec3(a + (static_cast<double>(i) / static_cast<double>(count)) * (b - a));
      const double h = p.z() - terrain.height_at(p.x(), p.y());
      if (!(h > 0)) {
        out.above_terrain = false;
        if (!terrain_reported) out.violations.push_back({"above_terrain", j, p, -h, metres(-h) + " below the terrain"});
        terrain_reported = true;
      }
      if (!(h >= band.min_m && h <= band.max_m)) {
        out.within_band = false;
        if (!band_reported) {
          const bool low = !(h >= band.min_m);
          const double by = low ? band.min_m - h : h - band.max_m;
          out.violations.push_back(
              {"within_band", j, p, by,
               metres(by) + (low ? " below z_min" : " above z_max") + " (height " + metres(h) + ")"});
        }
        band_reported = true;
      }
    }
    Vec2 outside;
    if (!geometry::segment_inside(outline, a.head<2>(), b.head<2>(), &outside)) {
      out.inside_area = false;
      if (!area_reported) {
        const double by = geometry::distance_outside(outline, outside);
        out.violations.push_back(
            {"inside_area", j, {outside.x(), outside.y(), a.z()}, by, metres(by) + " outside the area"});
      }
      area_reported = true;
    }
    if (path.size() == 1) break;
  }
  return out;
}

}  // namespace uavplan::cost
