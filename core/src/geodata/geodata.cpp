#include "uavplan/geodata/geodata.hpp"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_vsi.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <span>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "uavplan/io/number_text.hpp"
#include "uavplan/io/printable.hpp"
#include "uavplan/mission/limits.hpp"
#include "uavplan/mission/parameters.hpp"

namespace uavplan::geodata {

namespace {

// GDAL's messages go nowhere on their own: each failure below is one error
// of ours that quotes GDAL's last message, cut to a sane length.
//
// GDAL reads far more than files (issue 18): virtual file systems
// (/vsicurl/ sends HTTP), MEM::: pointers, VRTs that name other sources or
// run Python, sidecars beside the named file. It is set up as a reader of
// local files only: Python in VRTs off, no sidecar metadata, no directory
// listing, and every open restricted to an allow-list of drivers (no VRT).
void init_gdal() {
  static std::once_flag once;
  std::call_once(once, [] {
    // Set before the drivers register; these override the environment.
    CPLSetConfigOption("GDAL_VRT_ENABLE_PYTHON", "NO");
    CPLSetConfigOption("GDAL_PAM_ENABLED", "NO");
    CPLSetConfigOption("GDAL_DISABLE_READDIR_ON_OPEN", "EMPTY_DIR");
    CPLSetConfigOption("CPL_VSIL_CURL_ALLOWED_EXTENSIONS", ".none-allowed");
    CPLSetConfigOption("GDAL_HTTP_TIMEOUT", "1");
    CPLSetConfigOption("GDAL_HTTP_MAX_RETRY", "0");
    CPLSetConfigOption("OGR_GPKG_INTEGRITY_CHECK", "NO");
    // GDAL's block cache defaults to 5 % of the RAM (1.2 GB here): 64 MB
    // holds what one DEM window needs, and bounds what a file can take.
    CPLSetConfigOption("GDAL_CACHEMAX", "64");
    GDALAllRegister();
    CPLSetErrorHandler(CPLQuietErrorHandler);
  });
}

// The drivers uavplan opens geodata with, and no other (no VRT, no
// network, no database connection strings).
constexpr const char* kRasterDrivers[] = {"GTiff", "SRTMHGT", "AAIGrid", nullptr};
constexpr const char* kVectorDrivers[] = {"CSV", "GeoJSON", "KML", "LIBKML", "GPKG", nullptr};

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  std::string gdal = CPLGetLastErrorMsg();
  if (gdal.size() > 160) gdal = gdal.substr(0, 160) + "...";
  throw std::runtime_error(io::printable(file) + ": " + what +
                           (gdal.empty() ? "" : " (GDAL: " + io::printable(gdal) + ")"));
}

// The absolute path GDAL is given: a regular file, not a /vsi path, and
// absolute, so that no driver reads it as a connection string
// ("MEM:::...", "GPKG:file:table"). Every file beside it that GDAL could
// open as a sidecar (same name plus an extension, or the same stem) must be
// a regular file too: a FIFO there would block the open forever.
std::string local_file(const std::string& file) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path path = fs::absolute(file, ec).lexically_normal();
  const std::string shown = io::printable(file);
  if (ec || !fs::is_regular_file(path, ec)) throw std::runtime_error(shown + ": no such regular file");
  if (path.string().rfind("/vsi", 0) == 0) throw std::runtime_error(shown + ": GDAL virtual file paths are refused");
  // The text formats are parsed whole, at many times their size in memory.
  const std::string ext = path.extension().string();
  const bool text = ext == ".csv" || ext == ".CSV" || ext == ".geojson" || ext == ".json" || ext == ".kml" ||
                    ext == ".KML" || ext == ".asc";
  const auto limit = text ? mission::limits::kMaxGeodataTextBytes : mission::limits::kMaxGeodataFileBytes;
  if (const auto size = fs::file_size(path, ec); !ec && size > limit)
    throw std::runtime_error(shown + ": is " + std::to_string(size >> 20) + " MiB; at most " +
                             std::to_string(limit >> 20) + " MiB for this format");
  const std::string name = path.filename().string(), stem = path.stem().string();
  std::size_t seen = 0;
  for (const auto& entry : fs::directory_iterator(path.parent_path(), ec)) {
    if (++seen > 100000) break;  // a huge folder: the named file's own check stands
    const std::string other = entry.path().filename().string();
    const bool sidecar = other != name && (other.rfind(name + ".", 0) == 0 || other.rfind(stem + ".", 0) == 0);
    if (sidecar && !fs::is_regular_file(entry.path(), ec) && !fs::is_directory(entry.path(), ec))
      throw std::runtime_error(shown + ": " + io::printable(other) +
                               " beside it is not a regular file (GDAL would open it as a sidecar)");
  }
  return path.string();
}

OGRSpatialReference wgs84() {
  OGRSpatialReference s;
  s.importFromEPSG(4326);
  s.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);  // x = lon, y = lat
  return s;
}

struct GdalClose {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using Dataset = std::unique_ptr<GDALDataset, GdalClose>;

// GDAL cannot be interrupted: a read that has not ended within
// kMaxGeodataReadS (a file no budget above caught) ends the process with one
// clear line and exit 2, rather than hanging it (issue 18).
class ReadDeadline {
 public:
  explicit ReadDeadline(const std::string& file)
      : watch_([this, shown = io::printable(file)] {
          std::unique_lock lock(mutex_);
          const auto budget = std::chrono::duration<double>(mission::limits::kMaxGeodataReadS);
          if (!ended_.wait_for(lock, budget, [this] { return done_; })) {
            std::fprintf(stderr, "uavplan: %s: reading it took more than %.0f s: refused\n", shown.c_str(),
                         mission::limits::kMaxGeodataReadS);
            std::_Exit(2);
          }
        }) {}
  ~ReadDeadline() {
    {
      const std::lock_guard lock(mutex_);
      done_ = true;
    }
    ended_.notify_all();
    watch_.join();
  }
  ReadDeadline(const ReadDeadline&) = delete;
  ReadDeadline& operator=(const ReadDeadline&) = delete;

 private:
  std::mutex mutex_;
  std::condition_variable ended_;
  bool done_ = false;
  std::thread watch_;  // last: started once the others exist
};

// A GeoPackage layer may be a view: a query that SQLite runs on every read,
// which a recursive CTE keeps running forever (issue 18). Layers are read
// only as tables. The query is a constant: no name from the file enters it.
void refuse_views(GDALDataset& ds, const std::string& file) {
  const GDALDriver* driver = ds.GetDriver();
  if (!driver || std::string(driver->GetDescription()) != "GPKG") return;
  std::set<std::string> views;
  if (OGRLayer* rows = ds.ExecuteSQL("SELECT name FROM sqlite_master WHERE type = 'view'", nullptr, nullptr)) {
    for (auto& row : *rows) views.insert(row->GetFieldAsString(0));
    ds.ReleaseResultSet(rows);
  }
  for (OGRLayer* layer : ds.GetLayers())
    if (views.count(layer->GetName()))
      throw std::runtime_error(io::printable(file) + ": layer " + io::printable(layer->GetName()) +
                               " is a view (a query, which may not end): export it as a table");
}

// The attribute names read, case-insensitively, in this order (issue 17:
// a spreadsheet's `radius`/`height` columns were ignored for the defaults).
// A diameter is halved.
struct Attribute {
  const char* name;
  double scale;
};
constexpr Attribute kRadiusNames[] = {{"radius_m", 1},     {"radius", 1},     {"r", 1},
                                      {"diameter_m", 0.5}, {"diameter", 0.5}, {"d", 0.5}};
constexpr Attribute kHeightNames[] = {{"height_m", 1}, {"height", 1}, {"h", 1}, {"elevation", 1}};
constexpr Attribute kSeverityNames[] = {{"severity", 1}};

// A cell's text as one plain number, or nullopt. With a decimal comma
// ("2,5", a German spreadsheet's) a point is refused: "1.234,5" has a
// thousands separator, and "1.234" would be read a thousand times wrong.
std::optional<double> plain_number(std::string text, bool decimal_comma) {
  if (decimal_comma) {
    if (text.find('.') != std::string::npos) return std::nullopt;
    if (const auto comma = text.find(','); comma != std::string::npos) text[comma] = '.';
  }
  const char* begin = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  while (end && (*end == ' ' || *end == '\t')) ++end;
  if (end == begin || !end || *end != '\0') return std::nullopt;
  return v;
}

// The cell of field `i` as a number: a numeric field as it is, a text field
// only if all of it is one plain number ("2,5" and "7.5 m" are errors naming
// the cell, never 2 and 7.5).
double cell_number(OGRFeature& f, int i, const std::string& where, bool decimal_comma, const char* unit = "metres") {
  const OGRFieldType type = f.GetDefnRef()->GetFieldDefn(i)->GetType();
  if (type == OFTReal || type == OFTInteger || type == OFTInteger64) return f.GetFieldAsDouble(i);
  const std::string text = f.GetFieldAsString(i);
  if (const auto v = plain_number(text, decimal_comma)) return *v;
  throw std::runtime_error(where + ": " + io::printable(f.GetDefnRef()->GetFieldDefn(i)->GetNameRef()) + " '" +
                           io::printable(text.substr(0, 40)) + "' is not a number (" + unit + ", with a decimal " +
                           (decimal_comma ? "comma" : "point") + " and no unit)");
}

// The first of `names` (case-insensitively) set in the feature, as a
// number; `column` (obstacles_from.columns), when given, is the only name.
std::optional<double> number_field(OGRFeature& f, std::span<const Attribute> names, const std::string& column,
                                   double column_scale, const std::string& where, bool decimal_comma) {
  if (!column.empty()) {
    const int i = f.GetFieldIndex(column.c_str());
    if (i < 0 || !f.IsFieldSetAndNotNull(i)) return std::nullopt;
    return column_scale * cell_number(f, i, where, decimal_comma);
  }
  OGRFeatureDefn* defn = f.GetDefnRef();
  for (const Attribute& a : names)
    for (int i = 0; i < defn->GetFieldCount(); ++i)
      if (EQUAL(defn->GetFieldDefn(i)->GetNameRef(), a.name) && f.IsFieldSetAndNotNull(i))
        return a.scale * cell_number(f, i, where, decimal_comma);
  return std::nullopt;
}

std::string text_field(OGRFeature& f, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (const int i = f.GetFieldIndex(n); i >= 0 && f.IsFieldSetAndNotNull(i))
      return io::printable(f.GetFieldAsString(i));  // ids reach the terminal
  return {};
}

// The columns obstacles_from.columns names, each one the layer has: a
// misspelt header is an error naming the key and the header, with the
// headers the file has (never a silent fall-back to the defaults).
void check_columns(const ObstacleColumns& columns, OGRLayer& layer, bool csv, const std::string& shown) {
  OGRFeatureDefn* defn = layer.GetLayerDefn();
  const std::pair<const char*, const std::string*> named[] = {{"id", &columns.id},
                                                              {"radius_m", &columns.radius_m},
                                                              {"diameter_m", &columns.diameter_m},
                                                              {"height_m", &columns.height_m},
                                                              {"lat", &columns.lat},
                                                              {"lon", &columns.lon}};
  for (const auto& [key, header] : named) {
    if (header->empty()) continue;
    const std::string at = std::string("columns.") + key;
    if (!csv && (std::string(key) == "lat" || std::string(key) == "lon"))
      throw ColumnError(at, shown +
                                ": only a CSV has position columns; this file's features carry their own "
                                "geometry");
    if (defn->GetFieldIndex(header->c_str()) >= 0) continue;
    std::string headers;
    for (int i = 0; i < defn->GetFieldCount() && i < 20; ++i)
      headers += std::string(i ? ", " : "") + "'" + io::printable(defn->GetFieldDefn(i)->GetNameRef()) + "'";
    throw ColumnError(at, shown + ": layer " + io::printable(layer.GetName()) + " has no column '" +
                              io::printable(header->substr(0, 64)) +
                              "' (its columns: " + (headers.empty() ? "none" : headers) + ")");
  }
}

// GDAL's AAIGrid driver keeps the first of a header key given twice, where
// terrain.grid refuses it: an ESRI grid is checked by terrain.grid's own
// header reader before GDAL opens it, so that both refuse the same files
// in the same words. Identify reads only the first bytes.
void check_esri_ascii_header(const std::string& local, const std::string& file) {
  GDALDriverH driver = GDALIdentifyDriverEx(local.c_str(), GDAL_OF_RASTER, kRasterDrivers, nullptr);
  if (!driver || std::string(GDALGetDescription(driver)) != "AAIGrid") return;
  // The header only: its first lines (through VSI, so that a copy in
  // GDAL's memory reads the same).
  VSILFILE* f = VSIFOpenL(local.c_str(), "rb");
  if (!f) fail(file, "cannot be opened");
  std::string head(16384, '\0');
  head.resize(VSIFReadL(head.data(), 1, head.size(), f));
  VSIFCloseL(f);
  std::istringstream in(head);
  world::read_esri_ascii_header(in, io::printable(file));
}

}  // namespace

namespace {

// Metres per unit of a DEM's elevations: the band's unit type as GDAL
// gives it (GeoTIFF: from its vertical units; "m", "metre", "ft", "foot",
// "US survey foot", ...), else the vertical CRS's unit, else metres (SRTM
// and ESRI grids give none). An unknown unit is an error naming the file:
// guessing metres put waypoints underground (issue 28).
double elevation_unit_m(const std::string& unit_type, const OGRSpatialReference& crs, const std::string& file) {
  std::string unit;
  for (char ch : unit_type)
    if (ch != ' ' && ch != '_' && ch != '-' && ch != '.')
      unit += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (unit.empty() && crs.IsCompound()) {
    const char* name = nullptr;
    const double metres = crs.GetTargetLinearUnits("VERT_CS", &name);
    if (metres > 0 && std::isfinite(metres)) return metres;
  }
  if (unit.empty() || unit == "m" || unit == "metre" || unit == "meter" || unit == "metres" || unit == "meters")
    return 1.0;
  if (unit == "ft" || unit == "foot" || unit == "feet" || unit == "internationalfoot" || unit == "intlfoot" ||
      unit == "footinternational")
    return 0.3048;
  if (unit == "ussurveyfoot" || unit == "ussurveyfeet" || unit == "usft" || unit == "ftus" || unit == "footus" ||
      unit == "surveyfoot")
    return 1200.0 / 3937.0;
  if (unit == "cm" || unit == "centimetre" || unit == "centimeter") return 0.01;
  if (unit == "dm" || unit == "decimetre" || unit == "decimeter") return 0.1;
  if (unit == "mm" || unit == "millimetre" || unit == "millimeter") return 0.001;
  throw std::runtime_error(io::printable(file) + ": its elevations are in '" + io::printable(unit_type.substr(0, 40)) +
                           "', a unit uavplan does not know (metre, foot or US survey foot): convert it, e.g. "
                           "gdal_translate -scale, and set the unit type");
}

// One part of a feature: a point (a tree) or a polygon's outer ring (a
// building), in the layer's CRS.
struct Part {
  bool polygon = false;
  std::vector<std::pair<double, double>> xy;  // one point, or the ring's vertices
};

// The points and polygons of a geometry, multi-part ones and collections
// (KML MultiGeometry) taken apart: one part each (issue 28: six trees in a
// MultiPoint were one tree at their centroid). Curves are linearised. A line
// is refused: it is neither a tree nor a building.
void take_apart(const OGRGeometry& g, const std::string& where, std::vector<Part>& out, int depth = 0) {
  if (depth > 8) throw std::runtime_error(where + ": geometry collections nested more than 8 deep");
  if (out.size() > mission::limits::kMaxObstacles)
    throw std::runtime_error(where + ": more than " + std::to_string(mission::limits::kMaxObstacles) + " parts");
  if (g.hasCurveGeometry()) {
    const std::unique_ptr<OGRGeometry> linear(g.getLinearGeometry());
    if (!linear) throw std::runtime_error(where + ": a curve GDAL cannot linearise");
    take_apart(*linear, where, out, depth + 1);
    return;
  }
  switch (wkbFlatten(g.getGeometryType())) {
    case wkbPoint: {
      const OGRPoint& p = *g.toPoint();
      if (!p.IsEmpty()) out.push_back({false, {{p.getX(), p.getY()}}});
      return;
    }
    case wkbPolygon: {
      const OGRLinearRing* ring = g.toPolygon()->getExteriorRing();
      if (!ring || ring->IsEmpty()) return;
      if (ring->getNumPoints() > static_cast<int>(mission::limits::kMaxPolygonVertices) + 1)
        throw std::runtime_error(where + ": a polygon of " + std::to_string(ring->getNumPoints()) +
                                 " vertices; at most " + std::to_string(mission::limits::kMaxPolygonVertices) +
                                 " (simplify it, e.g. ogr2ogr -simplify 0.1)");
      Part part{true, {}};
      for (int i = 0; i < ring->getNumPoints(); ++i) part.xy.emplace_back(ring->getX(i), ring->getY(i));
      out.push_back(std::move(part));
      return;
    }
    case wkbMultiPoint:
    case wkbMultiPolygon:
    case wkbGeometryCollection:
      for (const OGRGeometry* sub : *g.toGeometryCollection())
        if (sub) take_apart(*sub, where, out, depth + 1);
      return;
    case wkbLineString:
    case wkbMultiLineString:
      throw std::runtime_error(where +
                               ": is a line; give trees as points and buildings or hedges as polygons "
                               "(their outline)");
    default:
      throw std::runtime_error(where + ": a " + std::string(OGRGeometryTypeToName(g.getGeometryType())) +
                               "; expected points (trees) or polygons (buildings)");
  }
}

// A position in lon/lat within the local frame's reach, or an error naming `where`.
Vec2 to_frame(double x, double y, OGRCoordinateTransformation* to_wgs84, const geodesy::LocalFrame& frame,
              const std::string& where) {
  if (to_wgs84 && !to_wgs84->Transform(1, &x, &y)) throw std::runtime_error(where + ": cannot be transformed to WGS84");
  if (!std::isfinite(x) || !std::isfinite(y) || std::abs(y) > 90 || std::abs(x) > 180)
    throw std::runtime_error(where + ": expected a position in lon/lat (got " + io::number_text(x) + ", " +
                             io::number_text(y) + ")");
  if (const double d = frame.distance_m(y, x); !(d <= mission::limits::kMaxGeodeticDistanceM))
    throw std::runtime_error(where + ": is " + io::number_text(std::round(d / 100) / 10) +
                             " km from the area's south-west corner (at most 141 km: farther, the local frame "
                             "would not hold)");
  return frame.to_enu(y, x);
}

// A polygon part as a footprint in the frame: closing and repeated
// vertices dropped, counter-clockwise, simple.
geometry::Polygon footprint_of(const Part& part, OGRCoordinateTransformation* to_wgs84,
                               const geodesy::LocalFrame& frame, const std::string& where) {
  geometry::Polygon ring;
  for (const auto& [x, y] : part.xy) {
    const Vec2 v = to_frame(x, y, to_wgs84, frame, where);
    if (ring.empty() || (v - ring.back()).norm() > 1e-6) ring.push_back(v);
  }
  while (ring.size() > 1 && (ring.front() - ring.back()).norm() <= 1e-6) ring.pop_back();
  if (const auto why = geometry::simple_polygon_problem(ring))
    throw std::runtime_error(where + ": the polygon is not a simple outline: " + *why);
  return world::normalized_footprint(std::move(ring));
}

// A CSV row's position from its own lat/lon columns (a mapping's, or the
// default names), read with the file's decimal mark: GDAL's own reading of
// "50,08" as a coordinate would be 50.
Part position_cells(OGRFeature& f, const ObstacleColumns& columns, const std::string& where, bool decimal_comma) {
  const auto cell = [&](const std::string& column, std::initializer_list<const char*> names, const char* what) {
    std::vector<const char*> tried;
    if (!column.empty())
      tried.push_back(column.c_str());
    else
      tried.assign(names);
    for (const char* n : tried)
      if (const int i = f.GetFieldIndex(n); i >= 0 && f.IsFieldSetAndNotNull(i))
        return cell_number(f, i, where, decimal_comma, "degrees");
    throw std::runtime_error(where + ": no " + what + " (a CSV needs a lat and a lon column, or columns.lat/lon)");
  };
  const double lat = cell(columns.lat, {"lat", "latitude", "y"}, "latitude");
  const double lon = cell(columns.lon, {"lon", "longitude", "lng", "long", "x"}, "longitude");
  return {false, {{lon, lat}}};
}

// Google Earth names every new pin "Untitled Placemark": an id given before
// gets the next free " (k)", so that each obstacle keeps one of its own.
class IdBook {
 public:
  std::string claim(std::string id) {
    if (ids_.count(id)) {
      int& k = next_number_[id];  // where the search for a free number goes on
      const std::string base = id;
      for (k = std::max(k, 2); ids_.count(base + " (" + std::to_string(k) + ")"); ++k) {
      }
      id = base + " (" + std::to_string(k++) + ")";
    }
    ids_.insert(id);
    return id;
  }

 private:
  std::set<std::string> ids_;
  std::map<std::string, int> next_number_;  // "Untitled Placemark" -> the next " (k)" to try
};

}  // namespace

Obstacles read_obstacles(const ObstacleSource& source, const geodesy::LocalFrame& frame, std::size_t max_obstacles) {
  init_gdal();
  const ReadDeadline deadline(source.file);
  const std::string file = local_file(source.file);
  const std::string shown = io::printable(source.file);
  const std::string ext = std::filesystem::path(source.file).extension().string();
  const bool csv = ext == ".csv" || ext == ".CSV";
  // A CSV whose positions are mapped, or written with decimal commas, is
  // read as a table: its lat/lon cells are read here, with its decimal mark.
  const ObstacleColumns& columns = source.columns;
  const bool own_positions = csv && (source.decimal_comma || !columns.lat.empty() || !columns.lon.empty());
  std::vector<std::string> options_text;
  if (own_positions)
    options_text = {"KEEP_GEOM_COLUMNS=YES"};
  else if (csv)
    options_text = {"X_POSSIBLE_NAMES=lon,Lon,LON,longitude,Longitude,LONGITUDE,lng,Lng,LNG,long,Long,LONG,x,X",
                    "Y_POSSIBLE_NAMES=lat,Lat,LAT,latitude,Latitude,LATITUDE,y,Y", "KEEP_GEOM_COLUMNS=NO"};
  std::vector<char*> options;
  for (auto& o : options_text) options.push_back(o.data());
  options.push_back(nullptr);
  CPLErrorReset();
  Dataset ds(static_cast<GDALDataset*>(
      GDALOpenEx(file.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, kVectorDrivers, options.data(), nullptr)));
  if (!ds) fail(source.file, "not a vector file uavplan reads (CSV, GeoJSON, KML, GeoPackage)");
  refuse_views(*ds, source.file);
  const std::string driver = ds->GetDriver() ? ds->GetDriver()->GetDescription() : "";
  const bool table_of_positions = driver == "CSV";

  using mission::parameter, mission::interval_text;
  const auto& r_range = parameter("obstacles[].radius_m").range;
  const auto& h_range = parameter("obstacles[].height_m").range;
  const auto& s_range = parameter("obstacles[].severity").range;
  const OGRSpatialReference target = wgs84();
  Obstacles out;
  IdBook ids;
  std::size_t spatial_layers = 0;
  for (OGRLayer* layer : ds->GetLayers()) {
    // A GeoPackage holds other tables beside its layers (QGIS keeps its
    // styles in layer_styles): a table without geometry is no layer of
    // obstacles. A CSV without position columns is one, and says so below.
    if (!table_of_positions && layer->GetGeomType() == wkbNone) continue;
    ++spatial_layers;
    const OGRSpatialReference* crs = layer->GetSpatialRef();
    std::unique_ptr<OGRCoordinateTransformation> to_wgs84;
    // Already WGS84 (KML always, most GeoJSON): no transformation, which
    // PROJ might otherwise route through a datum shift of centimetres.
    const char* ignore_axes[] = {"IGNORE_DATA_AXIS_TO_SRS_AXIS_MAPPING=YES", "CRITERION=EQUIVALENT", nullptr};
    if (crs && !crs->IsSame(&target, ignore_axes)) {
      OGRSpatialReference from(*crs);
      from.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
      to_wgs84.reset(OGRCreateCoordinateTransformation(&from, &target));
      if (!to_wgs84)
        fail(source.file,
             std::string("layer ") + io::printable(layer->GetName()) + ": its CRS cannot be turned into WGS84");
    }
    check_columns(columns, *layer, csv, shown);
    layer->ResetReading();
    for (auto& feature : *layer) {
      const std::string where =
          shown + ": layer " + io::printable(layer->GetName()) + ", feature " + std::to_string(feature->GetFID());
      std::vector<Part> parts;
      if (own_positions) {
        parts.push_back(position_cells(*feature, columns, where, source.decimal_comma));
      } else {
        const OGRGeometry* g = feature->GetGeometryRef();
        if (!g || g->IsEmpty())
          throw std::runtime_error(where + ": no geometry" +
                                   (table_of_positions ? " (a CSV needs a lon, longitude, lng, long or x column and a "
                                                         "lat, latitude or y column)"
                                                       : ""));
        take_apart(*g, where, parts);
      }
      if (parts.empty()) throw std::runtime_error(where + ": no geometry (every part of it is empty)");
      const bool comma = source.decimal_comma;
      const auto radius = columns.diameter_m.empty()
                              ? number_field(*feature, kRadiusNames, columns.radius_m, 1, where, comma)
                              : number_field(*feature, kRadiusNames, columns.diameter_m, 0.5, where, comma);
      const auto height = number_field(*feature, kHeightNames, columns.height_m, 1, where, comma);
      const double severity = number_field(*feature, kSeverityNames, "", 1, where, comma).value_or(source.severity);
      std::string base = columns.id.empty() ? text_field(*feature, {"id", "name", "Name"})
                                            : text_field(*feature, {columns.id.c_str()});
      if (base.empty())
        base = std::filesystem::path(source.file).stem().string() + "-" +
               std::to_string(out.cylinders.size() + out.prisms.size() + 1);
      if (!height && !source.height_m)
        throw std::runtime_error(where +
                                 (columns.height_m.empty()
                                      ? ": no height_m attribute (or height, h, elevation)"
                                      : ": its '" + io::printable(columns.height_m) + "' cell is empty") +
                                 " and no default height_m");
      for (std::size_t k = 0; k < parts.size(); ++k) {
        const Part& part = parts[k];
        // One obstacle per part; a feature of several parts names each.
        const std::string id = ids.claim(parts.size() == 1 ? base : base + " (part " + std::to_string(k + 1) + ")");
        const std::string named = where + " ('" + id.substr(0, 64) + "')";
        if (part.polygon) {
          world::Prism p;
          p.id = id;
          p.footprint = footprint_of(part, to_wgs84.get(), frame, named);
          p.height = height.value_or(source.height_m.value_or(0));
          p.severity = severity;
          if (!h_range.contains(p.height) || !s_range.contains(p.severity))
            throw std::runtime_error(named + ": expected height_m in " + interval_text(h_range) + ", severity in " +
                                     interval_text(s_range));
          out.prisms.push_back(std::move(p));
        } else {
          if (!radius && !source.radius_m)
            throw std::runtime_error(
                where +
                (columns.radius_m.empty() && columns.diameter_m.empty()
                     ? ": no radius_m attribute (or radius, r, diameter_m, diameter, d)"
                     : ": its '" + io::printable(columns.radius_m + columns.diameter_m) + "' cell is empty") +
                " and no default radius_m");
          world::Cylinder c;
          c.id = id;
          c.center = to_frame(part.xy[0].first, part.xy[0].second, to_wgs84.get(), frame, where);
          c.radius = radius.value_or(source.radius_m.value_or(0));
          c.height = height.value_or(source.height_m.value_or(0));
          c.severity = severity;
          if (!r_range.contains(c.radius) || !h_range.contains(c.height) || !s_range.contains(c.severity))
            throw std::runtime_error(named + ": expected radius_m in " + interval_text(r_range) + ", height_m in " +
                                     interval_text(h_range) + ", severity in " + interval_text(s_range));
          out.cylinders.push_back(std::move(c));
        }
        if (out.cylinders.size() + out.prisms.size() > max_obstacles)
          throw std::runtime_error(shown + ": more than " + std::to_string(max_obstacles) + " obstacles");
      }
    }
  }
  if (spatial_layers == 0 && !source.allow_empty)
    throw std::runtime_error(shown + ": no layer with geometry (only tables: " + driver +
                             "); say allow_empty: true if the field has no obstacles");
  // A source that yields nothing is far likelier a broken file than an empty
  // field: planning as if there were no trees would be wrong.
  if (out.cylinders.empty() && out.prisms.empty() && !source.allow_empty)
    throw std::runtime_error(shown + ": no features (say allow_empty: true if the field has no obstacles)");
  return out;
}

namespace {

// GDAL's ESRI grid reader does not skip a byte-order mark (a Windows
// editor's): a text raster that starts with one is given to GDAL as a copy
// without it in GDAL's memory file system, with its .prj beside it.
class WithoutBom {
 public:
  explicit WithoutBom(const std::string& local) : path_(local) {
    std::ifstream in(local, std::ios::binary);
    char head[3] = {};
    if (!in.read(head, 3) || std::string(head, 3) != "\xef\xbb\xbf") return;
    static std::atomic<unsigned> count{0};
    const std::string dir = "/vsimem/uavplan-" + std::to_string(::getpid()) + "-" + std::to_string(count++);
    const std::filesystem::path source(local);
    path_ = dir + "/" + source.filename().string();
    copy(in, path_);
    std::filesystem::path prj = source;
    prj.replace_extension(".prj");
    std::error_code ec;
    if (std::filesystem::is_regular_file(prj, ec) && std::filesystem::file_size(prj, ec) < (1u << 20)) {
      std::ifstream p(prj, std::ios::binary);
      copy(p, dir + "/" + prj.filename().string());
    }
  }
  ~WithoutBom() {
    for (const auto& m : made_) VSIUnlink(m.c_str());
  }
  WithoutBom(const WithoutBom&) = delete;
  WithoutBom& operator=(const WithoutBom&) = delete;
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  void copy(std::istream& in, const std::string& to) {
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    VSILFILE* f = VSIFOpenL(to.c_str(), "wb");
    if (!f) return;
    VSIFWriteL(bytes.data(), 1, bytes.size(), f);
    VSIFCloseL(f);
    made_.push_back(to);
  }
  std::string path_;
  std::vector<std::string> made_;
};

}  // namespace

world::ElevationGrid read_dem(const std::string& file, const geodesy::LocalFrame& frame, const world::Area& box,
                              std::size_t max_cells) {
  init_gdal();
  const ReadDeadline deadline(file);
  const WithoutBom text(local_file(file));
  const std::string& local = text.path();
  CPLErrorReset();
  check_esri_ascii_header(local, file);
  Dataset ds(static_cast<GDALDataset*>(
      GDALOpenEx(local.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, kRasterDrivers, nullptr, nullptr)));
  if (!ds) fail(file, "not a raster uavplan reads (GeoTIFF, SRTM .hgt, ESRI ASCII grid)");
  double gt[6];
  if (ds->GetGeoTransform(gt) != CE_None || gt[2] != 0 || gt[4] != 0)
    fail(file, "expected a north-up georeferenced raster");
  const OGRSpatialReference* crs = ds->GetSpatialRef();
  if (!crs) fail(file, "the DEM has no CRS");
  OGRSpatialReference dem_crs(*crs);
  dem_crs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  const OGRSpatialReference from = wgs84();
  std::unique_ptr<OGRCoordinateTransformation> to_dem(OGRCreateCoordinateTransformation(&from, &dem_crs));
  if (!to_dem) fail(file, "its CRS cannot be reached from WGS84");
  GDALRasterBand* band = ds->GetRasterBand(1);
  if (!band) fail(file, "no raster band");
  if (GDALDataTypeIsComplex(band->GetRasterDataType()))
    fail(file, std::string("its cells are complex numbers (") + GDALGetDataTypeName(band->GetRasterDataType()) +
                   "), not elevations");
  int has_nodata = 0;
  const double nodata = band->GetNoDataValue(&has_nodata);
  // Elevations as the file means them (issue 28: a DEM in feet went 12.7 m
  // underground, an Int16 DEM with scale 0.1 75 m): raw * scale + offset, in
  // the band's unit.
  int has_scale = 0, has_offset = 0;
  const double scale = band->GetScale(&has_scale), offset = band->GetOffset(&has_offset);
  if (!std::isfinite(scale) || !std::isfinite(offset) || scale == 0)
    fail(file, "its scale (" + io::number_text(scale) + ") or offset (" + io::number_text(offset) +
                   ") is not a usable number");
  const double to_metres = elevation_unit_m(band->GetUnitType(), dem_crs, file);

  // The ENU grid: about the DEM's resolution, capped by max_cells.
  const double pixel_deg_or_m = std::min(std::abs(gt[1]), std::abs(gt[5]));
  const double native_m =
      dem_crs.IsGeographic() ? pixel_deg_or_m * 111320.0 : pixel_deg_or_m * dem_crs.GetLinearUnits();
  const double w = box.x_max_m - box.x_min_m, d = box.y_max_m - box.y_min_m;
  double cell = std::max(native_m, 0.1);
  if ((w / cell + 2) * (d / cell + 2) > static_cast<double>(max_cells))
    cell = std::sqrt(w * d / (0.9 * static_cast<double>(max_cells))) + 1e-9;
  const int cols = static_cast<int>(std::ceil(w / cell)) + 1, rows = static_cast<int>(std::ceil(d / cell)) + 1;
  const auto n = static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows);
  // The grid's last row and column may lie up to a cell past the box: the
  // DEM need cover the box only, judged on its pixels' footprints (issue 28:
  // a DEM of 24 m pixels over the field was refused for a grid point 18 m
  // beyond its east edge); a node past the DEM takes its nearest edge value.
  std::vector<double> px(n), py(n);
  std::vector<bool> in_box(n);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const double x = box.x_min_m + c * cell, y = box.y_min_m + r * cell;
      in_box[static_cast<std::size_t>(r * cols + c)] = x <= box.x_max_m && y <= box.y_max_m;
      const auto g = frame.to_geodetic({x, y, 0});
      px[static_cast<std::size_t>(r * cols + c)] = g.lon_deg;
      py[static_cast<std::size_t>(r * cols + c)] = g.lat_deg;
    }
  if (!to_dem->Transform(static_cast<int>(n), px.data(), py.data()))
    fail(file, "cannot transform the area into its CRS");
  // The box's edges between grid points, in the DEM's CRS (a curve there
  // when the CRS is not the frame's): sampled every tenth of a cell.
  std::vector<double> ex, ey;
  constexpr int kEdgeSteps = 10;
  for (int side = 0; side < 4; ++side) {
    const int count = (side < 2 ? cols : rows) * kEdgeSteps;
    for (int i = 0; i <= count; ++i) {
      const double f = static_cast<double>(i) / count;
      const double x = side == 0 || side == 1 ? box.x_min_m + f * w : (side == 2 ? box.x_min_m : box.x_max_m);
      const double y = side == 2 || side == 3 ? box.y_min_m + f * d : (side == 0 ? box.y_min_m : box.y_max_m);
      const auto g = frame.to_geodetic({x, y, 0});
      ex.push_back(g.lon_deg);
      ey.push_back(g.lat_deg);
    }
  }
  if (!to_dem->Transform(static_cast<int>(ex.size()), ex.data(), ey.data()))
    fail(file, "cannot transform the area into its CRS");
  // Fractional pixel coordinates (centres at k + 0.5); the span of those in
  // the box (its nodes and edges), which the pixels must cover.
  double u_lo = INFINITY, u_hi = -INFINITY, v_lo = INFINITY, v_hi = -INFINITY;
  const auto to_pixel = [&](double& x, double& y, bool covered) {
    x = (x - gt[0]) / gt[1] - 0.5;
    y = (y - gt[3]) / gt[5] - 0.5;
    if (!covered) return;
    u_lo = std::min(u_lo, x), u_hi = std::max(u_hi, x);
    v_lo = std::min(v_lo, y), v_hi = std::max(v_hi, y);
  };
  for (std::size_t i = 0; i < n; ++i) to_pixel(px[i], py[i], in_box[i]);
  for (std::size_t i = 0; i < ex.size(); ++i) to_pixel(ex[i], ey[i], true);
  const int size_x = ds->GetRasterXSize(), size_y = ds->GetRasterYSize();
  // Pixel k covers [k - 0.5, k + 0.5] in these coordinates: the footprints
  // of all of them, [-0.5, size - 0.5], must hold the box.
  constexpr double kSlack = 1e-6;  // rounding of the transform, in pixels
  if (!(u_lo >= -0.5 - kSlack && v_lo >= -0.5 - kSlack && u_hi <= size_x - 0.5 + kSlack &&
        v_hi <= size_y - 0.5 + kSlack)) {
    std::ostringstream msg;
    msg << io::printable(file) << ": the DEM's pixels do not cover the area's box (it would need pixel columns "
        << io::number_text(std::floor(u_lo + 0.5)) << ".." << io::number_text(std::floor(u_hi + 0.5)) << " and rows "
        << io::number_text(std::floor(v_lo + 0.5)) << ".." << io::number_text(std::floor(v_hi + 0.5)) << "; it has 0.."
        << size_x - 1 << " and 0.." << size_y - 1 << ")";
    throw std::runtime_error(msg.str());
  }
  // The window every node reads (one past the box clamped onto the DEM).
  for (std::size_t i = 0; i < n; ++i) {
    const double u = std::clamp(px[i], 0.0, size_x - 1.0), v = std::clamp(py[i], 0.0, size_y - 1.0);
    u_lo = std::min(u_lo, u), u_hi = std::max(u_hi, u);
    v_lo = std::min(v_lo, v), v_hi = std::max(v_hi, v);
  }
  const int x0 = std::max(0, static_cast<int>(std::floor(u_lo))), y0 = std::max(0, static_cast<int>(std::floor(v_lo)));
  const int x1 = std::min(size_x - 1, static_cast<int>(std::ceil(u_hi))),
            y1 = std::min(size_y - 1, static_cast<int>(std::ceil(v_hi)));
  const int wx = x1 - x0 + 1, wy = y1 - y0 + 1;
  if (static_cast<double>(wx) * wy > static_cast<double>(mission::limits::kMaxDemWindowCells))
    throw std::runtime_error(io::printable(file) + ": the part covering the area is over " +
                             std::to_string(mission::limits::kMaxDemWindowCells >> 20) +
                             " M cells: resample it coarser (gdalwarp -tr)");
  std::vector<double> window(static_cast<std::size_t>(wx) * static_cast<std::size_t>(wy));
  if (band->RasterIO(GF_Read, x0, y0, wx, wy, window.data(), wx, wy, GDT_Float64, 0, 0) != CE_None)
    fail(file, "cannot read the elevations");
  const auto at = [&](int x, int y) { return window[static_cast<std::size_t>((y - y0) * wx + (x - x0))]; };

  world::ElevationGrid g;
  g.cols = cols;
  g.rows = rows;
  g.x0 = box.x_min_m;
  g.y0 = box.y_min_m;
  g.cell_size = cell;
  g.z.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double u = std::clamp(px[i], 0.0, size_x - 1.0), v = std::clamp(py[i], 0.0, size_y - 1.0);
    const int c0 = std::min(static_cast<int>(u), std::max(x1 - 1, x0)),
              r0 = std::min(static_cast<int>(v), std::max(y1 - 1, y0));
    const int c1 = std::min(c0 + 1, x1), r1 = std::min(r0 + 1, y1);
    const double fu = u - c0, fv = v - r0;
    double corners[4] = {at(c0, r0), at(c1, r0), at(c0, r1), at(c1, r1)};
    for (double& e : corners) {
      if ((has_nodata && e == nodata) || !std::isfinite(e))
        throw std::runtime_error(io::printable(file) + ": NODATA in the area");
      e = (e * (has_scale ? scale : 1.0) + (has_offset ? offset : 0.0)) * to_metres;
      if (!(e >= mission::limits::kMinElevationM && e <= mission::limits::kMaxElevationM))
        throw std::runtime_error(io::printable(file) + ": an elevation of " + io::number_text(e) +
                                 " m in the area, outside -1000..10000 m");
    }
    const double top = corners[0] * (1 - fu) + corners[1] * fu, bottom = corners[2] * (1 - fu) + corners[3] * fu;
    g.z[i] = top * (1 - fv) + bottom * fv - frame.ref_alt_m();
  }
  return g;
}

}  // namespace uavplan::geodata
