#pragma once
// Field data in, through GDAL/OGR: obstacles from a vector file and terrain
// from a DEM, in any CRS GDAL knows, brought into the mission's ENU frame.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "uavplan/geodesy/local_frame.hpp"
#include "uavplan/world/cylinder.hpp"
#include "uavplan/world/terrain.hpp"
#include "uavplan/world/world.hpp"

namespace uavplan::geodata {

/// obstacles_from: a CSV (columns lon/lat or x/y, WGS84), GeoJSON, KML
/// (Google Earth placemarks; ExtendedData read) or GeoPackage. A point is a
/// tree (a cylinder); a polygon is a building (a prism: its outer ring and
/// height_m); multi-part features (MultiPoint, MultiPolygon, KML
/// MultiGeometry) give one obstacle per part. Per feature the attributes
/// `radius_m`, `height_m`, `severity` and `id` (else `name`/`Name`) are
/// used; the defaults fill in what a feature lacks.
///
/// A spreadsheet's own headers ("Crown diameter (m)", "Tree") are mapped by
/// `columns` (obstacles_from.columns); a German export (semicolons, decimal
/// commas) is read with `decimal_comma`.
struct ObstacleColumns {
  std::string id, radius_m, diameter_m, height_m, lat, lon;  ///< header names; empty: the defaults
  [[nodiscard]] bool any() const {
    return !id.empty() || !radius_m.empty() || !diameter_m.empty() || !height_m.empty() || !lat.empty() || !lon.empty();
  }
};

/// A column named in obstacles_from.columns that the file does not have
/// (or cannot have): `key` is the mission key (`columns.height_m`).
struct ColumnError : std::runtime_error {
  ColumnError(std::string k, const std::string& what) : std::runtime_error(what), key(std::move(k)) {}
  std::string key;
};

struct ObstacleSource {
  std::string file;
  ObstacleColumns columns;
  bool decimal_comma = false;      ///< numbers as "2,5" (and semicolons between cells)
  std::optional<double> radius_m;  ///< default radius
  std::optional<double> height_m;  ///< default height
  double severity = 1;
  bool allow_empty = false;  ///< a file with no features is an error unless the mission allows it
  /// An ENU mission's: a CSV's x and y columns are metres east and north of
  /// the origin, as its own obstacles' x and y are (lon/lat columns stay degrees).
  bool xy_metres = false;
};

/// What one source holds.
struct Obstacles {
  std::vector<world::Cylinder> cylinders;
  std::vector<world::Prism> prisms;
  /// The ids of those whose radius or height cell (a column the layer has)
  /// was empty or null, so that the source's default was taken: a survey's
  /// gap, which the mission's notes name.
  std::vector<std::string> blank_radius, blank_height;
};

/// Throws std::runtime_error naming the file, the feature and what is wrong.
Obstacles read_obstacles(const ObstacleSource& source, const geodesy::LocalFrame& frame, std::size_t max_obstacles);

/// A DEM (GeoTIFF, SRTM .hgt, anything GDAL reads, any CRS) resampled
/// bilinearly onto an ENU grid over `box` (the area's bounding box), at
/// about the DEM's own resolution and at most `max_cells` cells. Elevations
/// as the file means them: raw * scale + offset, in its unit (metre, foot,
/// US survey foot; none given: metres). Heights become ENU z (elevation -
/// ref_alt_m). Throws std::runtime_error when the DEM cannot be read, has
/// no CRS, an unknown unit, NODATA in the area or pixels that do not cover
/// the box.
world::ElevationGrid read_dem(const std::string& file, const geodesy::LocalFrame& frame, const world::Area& box,
                              std::size_t max_cells);

}  // namespace uavplan::geodata
