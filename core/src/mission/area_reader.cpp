// area: its corners or size (the decision box and the field polygon), its
// height and ENU origin; positions in the mission's frame.
#include <cmath>

#include "uavplan/geometry/polygon.hpp"
#include "uavplan/io/number_text.hpp"
#include "uavplan/mission/limits.hpp"
#include "yaml_reader.hpp"

namespace uavplan::mission::reading {

namespace {

// Where a position far from the area would be near it with its lat and lon
// swapped, the likelier slip is a swap: here, or in area.corners (the two
// are the same test, each swapped against the other).
std::string swapped_hint(const geodesy::LocalFrame& area, double lat, double lon) {
  if (std::abs(lon) <= 90 && area.distance_m(lon, lat) <= limits::kMaxGeodeticDistanceM)
    return "; with lat and lon swapped, here or in area.corners ([lat, lon] pairs), it would lie in reach";
  return "";
}

}  // namespace

Vec2 read_position(const Context& c, const YAML::Node& node, const std::string& path) {
  if (c.frame == Frame::geodetic) {
    const double lat = c.r.number(c.r.required(node, path, "lat"), path + ".lat");
    const double lon = c.r.number(c.r.required(node, path, "lon"), path + ".lon");
    if (!table::kLatitude.contains(lat) || !table::kLongitude.contains(lon))
      c.r.fail(node, path, "expected lat in [-90, 90], lon in [-180, 180]");
    if (const double d = c.geo->distance_m(lat, lon); !(d <= limits::kMaxGeodeticDistanceM))
      c.r.fail(node, path,
               "is " + io::number_text(std::round(d / 100) / 10) +
                   " km from the area's south-west corner (at most 141 km)" + swapped_hint(*c.geo, lat, lon));
    return c.geo->to_enu(lat, lon);
  }
  return {c.r.number(c.r.required(node, path, "x"), path + ".x"),
          c.r.number(c.r.required(node, path, "y"), path + ".y")};
}

namespace {

// Sets the decision box to the polygon's bounding box and checks the
// polygon is a simple one of bounded size.
void set_polygon(const Reader& r, const YAML::Node& node, const std::string& path, geometry::Polygon polygon,
                 world::Area& area) {
  if (const auto problem = geometry::simple_polygon_problem(polygon)) r.fail(node, path, *problem);
  const auto [lo, hi] = geometry::bounding_box(polygon);
  area.x_min_m = lo.x();
  area.y_min_m = lo.y();
  area.x_max_m = hi.x();
  area.y_max_m = hi.y();
  area.polygon = std::move(polygon);
}

void check_extent(const Reader& r, const YAML::Node& node, const std::string& path, const world::Area& area) {
  const double w = area.x_max_m - area.x_min_m, d = area.y_max_m - area.y_min_m;
  if (w <= 0.01 || d <= 0.01) r.fail(node, path, "the corners do not span an area (width and depth must be positive)");
  if (w > limits::kMaxAreaExtentM || d > limits::kMaxAreaExtentM)
    r.fail(node, path,
           "the area is " + io::number_text(w) + " x " + io::number_text(d) + " m; expected at most 50 km a side");
}

geometry::Polygon read_enu_polygon(const Reader& r, const YAML::Node& node, const std::string& path) {
  if (!node.IsSequence() || node.size() < 3 || node.size() > limits::kMaxPolygonVertices)
    r.fail(node, path, "expected 3 to 1024 vertices, each [x, y]");
  geometry::Polygon polygon;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string p = path + "[" + std::to_string(i) + "]";
    const auto v = r.numbers(node[i], p, 2);
    if (std::abs(v[0]) > limits::kMaxCoordinateM || std::abs(v[1]) > limits::kMaxCoordinateM)
      r.fail(node[i], p, "expected coordinates within 100 km of the origin");
    polygon.emplace_back(v[0], v[1]);
  }
  return polygon;
}

}  // namespace

void read_area(Context& c, const YAML::Node& root, Mission& m) {
  const Reader& r = c.r;
  const YAML::Node area = r.required(root, "", "area");
  if (c.frame == Frame::geodetic)
    r.expect_map(area, "area", {"corners", "ref_alt_m", "height_m"});
  else
    r.expect_map(area, "area", {"size_m", "polygon_m", "origin", "ref_alt_m", "height_m"});
  r.optional(area, "area", "ref_alt_m", [&](const YAML::Node& n, const std::string& p) {
    c.ref_alt = r.value(n, p, parameter("area.ref_alt_m"));
    c.ref_alt_given = true;
  });
  r.required(area, "area", "height_m");
  r.read_numbers(area, "area", m);

  if (c.frame == Frame::enu) {
    if (area["size_m"] && area["polygon_m"]) r.fail(area, "area", "expected one of size_m or polygon_m, not both");
    if (area["polygon_m"]) {
      set_polygon(r, area["polygon_m"], "area.polygon_m", read_enu_polygon(r, area["polygon_m"], "area.polygon_m"),
                  m.world.area);
      check_extent(r, area["polygon_m"], "area.polygon_m", m.world.area);
    } else {
      const YAML::Node size = r.required(area, "area", "size_m");
      const auto wd = r.numbers(size, "area.size_m", 2);
      if (wd[0] <= 0 || wd[1] <= 0) r.fail(size, "area.size_m", "expected a positive width and depth");
      m.world.area.x_max_m = wd[0];
      m.world.area.y_max_m = wd[1];
      check_extent(r, size, "area.size_m", m.world.area);
    }
    r.optional(area, "area", "origin", [&](const YAML::Node& n, const std::string& p) {
      r.expect_map(n, p, {"lat", "lon"});
      const double lat = r.value(r.required(n, p, "lat"), p + ".lat", parameter("area.origin.lat"));
      const double lon = r.value(r.required(n, p, "lon"), p + ".lon", parameter("area.origin.lon"));
      c.geo.emplace(lat, lon, c.ref_alt);  // for vehicle files; positions stay in x/y
    });
    return;
  }
  const YAML::Node corners = r.required(area, "area", "corners");
  if (!corners.IsSequence() || corners.size() < 2 || corners.size() > limits::kMaxPolygonVertices)
    r.fail(corners, "area.corners", "expected 2 opposite corners, or 3 or more in order (a polygon), each [lat, lon]");
  std::vector<std::pair<double, double>> latlon;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const std::string p = "area.corners[" + std::to_string(i) + "]";
    const auto v = r.numbers(corners[i], p, 2);
    if (!table::kLatitude.contains(v[0]) || !table::kLongitude.contains(v[1]))
      r.fail(corners[i], p, "expected [lat, lon] in degrees");
    latlon.emplace_back(v[0], v[1]);
  }
  double lat0 = 90, lon0 = 180;
  // The western-most longitude, also for a field across the 180th meridian
  // (corners at 179.99 and -179.99: the west is the positive one).
  double lon_min = INFINITY, lon_max = -INFINITY;
  for (const auto& [lat, lon] : latlon) {
    lat0 = std::min(lat0, lat);
    lon_min = std::min(lon_min, lon);
    lon_max = std::max(lon_max, lon);
  }
  if (lon_max - lon_min > 180)
    for (const auto& [lat, lon] : latlon) lon0 = std::min(lon0, lon < 0 ? lon + 360 : lon);
  else
    lon0 = lon_min;
  if (lon0 >= 180) lon0 -= 360;
  c.geo.emplace(lat0, lon0, c.ref_alt);
  for (std::size_t i = 0; i < latlon.size(); ++i)
    if (!(c.geo->distance_m(latlon[i].first, latlon[i].second) <= limits::kMaxGeodeticDistanceM))
      r.fail(corners[i], "area.corners[" + std::to_string(i) + "]",
             "is more than 141 km from the south-west corner: the field is too large or wraps the Earth");
  if (latlon.size() == 2) {
    double width = 0, depth = 0;
    for (const auto& [lat, lon] : latlon) {
      const Vec2 e = c.geo->to_enu(lat, lon);
      width = std::max(width, e.x());
      depth = std::max(depth, e.y());
    }
    m.world.area.x_max_m = width;
    m.world.area.y_max_m = depth;
  } else {
    geometry::Polygon polygon;
    for (const auto& [lat, lon] : latlon) polygon.push_back(c.geo->to_enu(lat, lon));
    set_polygon(r, corners, "area.corners", std::move(polygon), m.world.area);
  }
  check_extent(r, corners, "area.corners", m.world.area);
}

}  // namespace uavplan::mission::reading
