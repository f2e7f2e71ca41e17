#pragma once
// Field data in, through GDAL/OGR: obstacles from a vector file and terrain
// from a DEM, in any CRS GDAL knows, brought into the mission's ENU frame.
#include <optional>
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
struct ObstacleSource {
  std::string file;
  std::optional<double> radius_m;  ///< default radius
  std::optional<double> height_m;  ///< default height
  double severity = 1;
  bool allow_empty = false;  ///< a file with no features is an error unless the mission allows it
};

/// What one source holds.
struct Obstacles {
  std::vector<world::Cylinder> cylinders;
  std::vector<world::Prism> prisms;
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
