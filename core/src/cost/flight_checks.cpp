#include "uavplan/cost/flight_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

namespace uavplan::cost {

namespace {

// A segment longer than this many samples is checked at this many: the
// mission limits keep real segments far below it (50 km / 0.25 m = 2e5), so
// it only bounds the time a hostile path can take.
constexpr double kMaxSamplesPerSegment = 4e6;
// Samples per segment for how far outside the area a segment goes.
constexpr std::size_t kAreaSamples = 256;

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
  // The worst sample of each check: what a person must fix, not the first
  // sample past the limit (a waypoint 6 m too high was reported as "0.04 m
  // above" where its segment first left the band).
  std::optional<FlightViolation> terrain_worst, band_worst, area_worst;
  const auto keep_worst = [](std::optional<FlightViolation>& worst, FlightViolation v) {
    if (!worst || v.by_m > worst->by_m) worst = std::move(v);
  };
  for (std::size_t j = 0; j + 1 < path.size() || (j == 0 && path.size() == 1); ++j) {
    const Vec3& a = path[j];
    const Vec3& b = path.size() == 1 ? path[0] : path[j + 1];
    const double length = (b - a).norm();
    // On flat terrain the height above it is linear along a segment: its
    // ends are its samples' extremes, the same verdict and worst sample as
    // every 0.25 m (and a path that leaves the area by 100 km is judged in
    // microseconds, issue 28).
    const double steps = terrain.is_flat() ? std::min(std::ceil(length / kFlightCheckSpacingM), 1.0)
                                           : std::min(std::ceil(length / kFlightCheckSpacingM), kMaxSamplesPerSegment);
    const auto count = static_cast<std::size_t>(std::isfinite(steps) ? steps : kMaxSamplesPerSegment);
    for (std::size_t i = 0; i <= count; ++i) {
      const Vec3 p = count == 0 ? a : Vec3(a + (static_cast<double>(i) / static_cast<double>(count)) * (b - a));
      const double h = p.z() - terrain.height_at(p.x(), p.y());
      out.lowest_agl_m = std::min(out.lowest_agl_m, h);
      out.highest_agl_m = std::max(out.highest_agl_m, h);
      if (!(h > 0)) {
        out.above_terrain = false;
        if (!terrain_worst || -h > terrain_worst->by_m)
          keep_worst(terrain_worst, {"above_terrain", j, p, -h, metres(-h) + " below the terrain"});
      }
      if (!(h >= band.min_m && h <= band.max_m)) {
        out.within_band = false;
        const bool low = !(h >= band.min_m);
        const double by = low ? band.min_m - h : h - band.max_m;
        if (!band_worst || by > band_worst->by_m)
          keep_worst(band_worst,
                     {"within_band", j, p, by,
                      metres(by) + (low ? " below z_min" : " above z_max") + " (height " + metres(h) + ")"});
      }
    }
    Vec2 outside;
    if (!geometry::segment_inside(outline, a.head<2>(), b.head<2>(), &outside)) {
      out.inside_area = false;
      // The farthest out of the point the exact test found and samples
      // along the segment (at most kAreaSamples: the test stays O(N V)).
      Vec2 worst = outside;
      double by = geometry::distance_outside(outline, outside);
      const auto n = std::min<std::size_t>(count, kAreaSamples);
      for (std::size_t i = 0; i <= n; ++i) {
        const Vec2 p =
            n == 0
                ? a.head<2>()
                : Vec2(a.head<2>() + (static_cast<double>(i) / static_cast<double>(n)) * (b.head<2>() - a.head<2>()));
        if (const double d = geometry::distance_outside(outline, p); d > by) by = d, worst = p;
      }
      keep_worst(area_worst, {"inside_area", j, {worst.x(), worst.y(), a.z()}, by, metres(by) + " outside the area"});
    }
    if (path.size() == 1) break;
  }
  for (auto* worst : {&terrain_worst, &band_worst, &area_worst})
    if (*worst) out.violations.push_back(std::move(**worst));
  std::sort(out.violations.begin(), out.violations.end(),
            [](const FlightViolation& x, const FlightViolation& y) { return x.segment < y.segment; });
  return out;
}

}  // namespace uavplan::cost
