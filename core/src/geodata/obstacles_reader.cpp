#include "uavplan/geodata/geodata.hpp"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <stdexcept>

#include "csv_lines.hpp"
#include "gdal_access.hpp"
#include "uavplan/io/number_text.hpp"
#include "uavplan/io/printable.hpp"
#include "uavplan/mission/limits.hpp"
#include "uavplan/mission/parameters.hpp"

namespace uavplan::geodata {

namespace {

// Whether a cell is unset, null, or text of blanks only (a spreadsheet's
// empty cell is an empty string to GDAL's CSV driver).
bool cell_empty(const OGRFeature& feature, int i) {
  if (!feature.IsFieldSetAndNotNull(i)) return true;
  return std::string(feature.GetFieldAsString(i)).find_first_not_of(" \t") == std::string::npos;
}

// Whether every cell of a row is empty or blank.
bool every_cell_empty(const OGRFeature& feature) {
  for (int i = 0; i < feature.GetFieldCount(); ++i)
    if (!cell_empty(feature, i)) return false;
  return true;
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
  // A German spreadsheet's "3,0": the key that reads it (issue 31: the message did not say).
  const std::string hint =
      !decimal_comma && plain_number(text, true) ? "; a decimal comma: say decimal: comma in obstacles_from" : "";
  throw std::runtime_error(where + ": " + io::printable(f.GetDefnRef()->GetFieldDefn(i)->GetNameRef()) + " '" +
                           io::printable(text.substr(0, 40)) + "' is not a number (" + unit + ", with a decimal " +
                           (decimal_comma ? "comma" : "point") + " and no unit" + hint + ")");
}

// A layer's column names, quoted, the first 20: what an error about a
// column points the user to.
std::string column_names(OGRFeatureDefn& defn) {
  std::string headers;
  for (int i = 0; i < defn.GetFieldCount() && i < 20; ++i)
    headers += std::string(i ? ", " : "") + "'" + io::printable(defn.GetFieldDefn(i)->GetNameRef()) + "'";
  return headers.empty() ? "none" : headers;
}

// The first of `names` (case-insensitively) set in the feature, as a
// number; `column` (obstacles_from.columns), when given, is the only name.
std::optional<double> number_field(OGRFeature& f, std::span<const Attribute> names, const std::string& column,
                                   double column_scale, const std::string& where, bool decimal_comma) {
  if (!column.empty()) {
    const int i = f.GetFieldIndex(column.c_str());
    // An empty cell is no value: the default (obstacles_from.height_m) applies.
    if (i < 0 || cell_empty(f, i)) return std::nullopt;
    return column_scale * cell_number(f, i, where, decimal_comma);
  }
  OGRFeatureDefn* defn = f.GetDefnRef();
  for (const Attribute& a : names)
    for (int i = 0; i < defn->GetFieldCount(); ++i)
      if (EQUAL(defn->GetFieldDefn(i)->GetNameRef(), a.name) && !cell_empty(f, i))
        return a.scale * cell_number(f, i, where, decimal_comma);
  return std::nullopt;
}

// Whether the layer has a column number_field() reads for `names`.
bool has_number_column(OGRFeature& f, std::span<const Attribute> names, const std::string& column) {
  if (!column.empty()) return f.GetFieldIndex(column.c_str()) >= 0;
  for (const Attribute& a : names)
    if (f.GetFieldIndex(a.name) >= 0) return true;
  return false;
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
    throw ColumnError(at, shown + ": layer " + io::printable(layer.GetName()) + " has no column '" +
                              io::printable(header->substr(0, 64)) + "' (its columns: " + column_names(*defn) + ")");
  }
}

// One part of a feature: a point (a tree) or a polygon's outer ring (a
// building), in the layer's CRS.
struct Part {
  bool polygon = false;
  std::vector<std::pair<double, double>> xy;  // one point, or the ring's vertices
  bool enu = false;                           // a point in ENU metres (xy_metres), not in the layer's CRS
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

// The column names a CSV's position is looked for under when the mapping
// names none, as spreadsheets and GIS exports write them; in a geodetic
// mission x and y are lon and lat too (an ENU one's are metres: metre_cells).
constexpr std::array<const char*, 2> kLatitudeNames = {"lat", "latitude"};
constexpr std::array<const char*, 4> kLongitudeNames = {"lon", "longitude", "lng", "long"};

// GDAL's X_ or Y_POSSIBLE_NAMES value for `names` and then `also`, each as
// written, capitalised and in capitals: "lon,Lon,LON,longitude,...".
std::string possible_names(std::span<const char* const> names, const char* also) {
  std::vector<std::string> variants;
  const auto add = [&](std::string name) {
    const auto upper = [](char c) { return static_cast<char>(std::toupper(static_cast<unsigned char>(c))); };
    std::string capital = name, capitals = name;
    capital[0] = upper(capital[0]);
    std::transform(capitals.begin(), capitals.end(), capitals.begin(), upper);
    for (std::string* v : {&name, &capital, &capitals})
      if (std::find(variants.begin(), variants.end(), *v) == variants.end()) variants.push_back(*v);
  };
  for (const char* n : names) add(n);
  if (also) add(also);
  std::string out;
  for (const std::string& v : variants) out += (out.empty() ? "" : ",") + v;
  return out;
}

// A CSV row's position from its own lat/lon columns (a mapping's, or the
// default names), read with the file's decimal mark: GDAL's own reading of
// "50,08" as a coordinate would be 50.
Part position_cells(OGRFeature& f, const ObstacleColumns& columns, const std::string& where, bool decimal_comma) {
  const auto cell = [&](const std::string& column, const auto& names, const char* also, const char* what) {
    std::vector<const char*> tried;
    if (!column.empty()) {
      tried.push_back(column.c_str());
    } else {
      tried.assign(names.begin(), names.end());
      tried.push_back(also);
    }
    for (const char* n : tried)
      if (const int i = f.GetFieldIndex(n); i >= 0 && f.IsFieldSetAndNotNull(i))
        return cell_number(f, i, where, decimal_comma, "degrees");
    throw std::runtime_error(where + ": no " + what + " (a CSV needs a lat and a lon column, or columns.lat/lon)");
  };
  const double lat = cell(columns.lat, kLatitudeNames, "y", "latitude");
  const double lon = cell(columns.lon, kLongitudeNames, "x", "longitude");
  return {false, {{lon, lat}}};
}

bool has_degree_columns(OGRFeature& f) {
  const auto has = [&](const char* name) { return f.GetFieldIndex(name) >= 0; };
  return std::any_of(kLatitudeNames.begin(), kLatitudeNames.end(), has) ||
         std::any_of(kLongitudeNames.begin(), kLongitudeNames.end(), has);
}

// An ENU mission's CSV row without lon/lat: its x and y cells in metres, or
// nothing when it has none.
std::optional<Part> metre_cells(OGRFeature& f, const std::string& where, bool decimal_comma) {
  const int ix = f.GetFieldIndex("x"), iy = f.GetFieldIndex("y");  // any case
  if (ix < 0 || iy < 0) return std::nullopt;
  const double x = cell_number(f, ix, where, decimal_comma), y = cell_number(f, iy, where, decimal_comma);
  if (!(std::abs(x) <= mission::limits::kMaxCoordinateM) || !(std::abs(y) <= mission::limits::kMaxCoordinateM))
    throw std::runtime_error(where + ": x, y (" + io::number_text(x) + ", " + io::number_text(y) +
                             ") are metres from the ENU origin in an enu mission: at most 100 km");
  return Part{false, {{x, y}}, true};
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
  // In an ENU mission x and y are metres: GDAL takes only lon/lat as the
  // geometry, and a row without them is read from its x and y cells.
  const bool metre_positions = csv && !own_positions && source.xy_metres;
  std::vector<std::string> options_text;
  if (own_positions)
    options_text = {"KEEP_GEOM_COLUMNS=YES"};
  else if (metre_positions)
    options_text = {"X_POSSIBLE_NAMES=" + possible_names(kLongitudeNames, nullptr),
                    "Y_POSSIBLE_NAMES=" + possible_names(kLatitudeNames, nullptr), "KEEP_GEOM_COLUMNS=YES"};
  else if (csv)
    options_text = {"X_POSSIBLE_NAMES=" + possible_names(kLongitudeNames, "x"),
                    "Y_POSSIBLE_NAMES=" + possible_names(kLatitudeNames, "y"), "KEEP_GEOM_COLUMNS=NO"};
  std::vector<char*> options;
  for (auto& o : options_text) options.push_back(o.data());
  options.push_back(nullptr);
  CPLErrorReset();
  Dataset ds(static_cast<GDALDataset*>(
      GDALOpenEx(file.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, kVectorDrivers, options.data(), nullptr)));
  if (!ds) {
    refuse_virtual(file, source.file, GDAL_OF_VECTOR);
    fail(source.file, "not a vector file uavplan reads (it reads CSV, GeoJSON, KML and GeoPackage)");
  }
  refuse_views(*ds, source.file);
  const std::string driver = ds->GetDriver() ? ds->GetDriver()->GetDescription() : "";
  const bool table_of_positions = driver == "CSV";
  // The line of each row, for the errors that name one.
  const std::vector<std::size_t> csv_lines =
      table_of_positions ? csv_record_lines(file, mission::limits::kMaxObstacles + 1) : std::vector<std::size_t>{};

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
      // A spreadsheet's formatted empty row (";;;;" at the end of a
      // LibreOffice export) is no tree.
      if (table_of_positions && every_cell_empty(*feature)) continue;
      // Named as the user finds it: a CSV row by its line (header = line 1),
      // any other feature by its layer and number; and by its id, if it has one.
      const GIntBig fid = feature->GetFID();
      const bool counted = table_of_positions && fid >= 1 && static_cast<std::size_t>(fid) <= csv_lines.size();
      const std::string at =
          shown + ": " +
          (counted ? "line " + std::to_string(csv_lines[static_cast<std::size_t>(fid) - 1])
                   : "layer " + io::printable(layer->GetName()) + ", feature " + std::to_string(fid));
      std::string base = columns.id.empty() ? text_field(*feature, {"id", "name", "Name"})
                                            : text_field(*feature, {columns.id.c_str()});
      const std::string where = base.empty() ? at : at + " ('" + base.substr(0, 64) + "')";
      std::vector<Part> parts;
      if (own_positions) {
        std::optional<Part> metres;
        if (source.xy_metres && columns.lat.empty() && columns.lon.empty() && !has_degree_columns(*feature))
          metres = metre_cells(*feature, where, source.decimal_comma);
        parts.push_back(metres ? *metres : position_cells(*feature, columns, where, source.decimal_comma));
      } else {
        const OGRGeometry* g = feature->GetGeometryRef();
        const bool none = !g || g->IsEmpty();
        if (const auto metres =
                none && metre_positions ? metre_cells(*feature, where, source.decimal_comma) : std::nullopt) {
          parts.push_back(*metres);
        } else if (none) {
          throw std::runtime_error(
              where + ": no geometry" +
              (metre_positions ? " (a CSV needs x and y columns in metres, or lon and lat columns)"
               : table_of_positions
                   ? " (a CSV needs a lon, longitude, lng, long or x column and a lat, latitude or y column)"
                   : ""));
        } else {
          take_apart(*g, where, parts);
        }
      }
      if (parts.empty()) throw std::runtime_error(where + ": no geometry (every part of it is empty)");
      const bool comma = source.decimal_comma;
      const auto radius = columns.diameter_m.empty()
                              ? number_field(*feature, kRadiusNames, columns.radius_m, 1, where, comma)
                              : number_field(*feature, kRadiusNames, columns.diameter_m, 0.5, where, comma);
      const auto height = number_field(*feature, kHeightNames, columns.height_m, 1, where, comma);
      const double severity = number_field(*feature, kSeverityNames, "", 1, where, comma).value_or(source.severity);
      const bool given_id = !base.empty();
      if (base.empty())
        base = std::filesystem::path(source.file).stem().string() + "-" +
               std::to_string(out.cylinders.size() + out.prisms.size() + 1);
      if (!height && !source.height_m)
        throw std::runtime_error(where +
                                 (columns.height_m.empty()
                                      ? ": no height_m attribute (or height, h, elevation; its columns: " +
                                            column_names(*layer->GetLayerDefn()) + ": name one with columns.height_m)"
                                      : ": its '" + io::printable(columns.height_m) + "' cell is empty") +
                                 " and no default height_m");
      // A default taken for an empty cell of a column the layer has: named in a note.
      const bool blank_height = !height && has_number_column(*feature, kHeightNames, columns.height_m);
      const bool blank_radius =
          !radius &&
          has_number_column(*feature, kRadiusNames, columns.diameter_m.empty() ? columns.radius_m : columns.diameter_m);
      for (std::size_t k = 0; k < parts.size(); ++k) {
        const Part& part = parts[k];
        // One obstacle per part; a feature of several parts names each.
        const std::string id = ids.claim(parts.size() == 1 ? base : base + " (part " + std::to_string(k + 1) + ")");
        const std::string named =
            given_id && parts.size() == 1 && id == base ? where : at + " ('" + id.substr(0, 64) + "')";
        if (part.polygon) {
          world::Prism p;
          p.id = id;
          p.footprint = footprint_of(part, to_wgs84.get(), frame, named);
          p.height = height.value_or(source.height_m.value_or(0));
          p.severity = severity;
          if (!h_range.contains(p.height) || !s_range.contains(p.severity))
            throw std::runtime_error(named + ": expected height_m in " + interval_text(h_range) + ", severity in " +
                                     interval_text(s_range));
          if (blank_height) out.blank_height.push_back(p.id);
          out.prisms.push_back(std::move(p));
        } else {
          if (!radius && !source.radius_m)
            throw std::runtime_error(
                where +
                (columns.radius_m.empty() && columns.diameter_m.empty()
                     ? ": no radius_m attribute (or radius, r, diameter_m, diameter, d; its columns: " +
                           column_names(*layer->GetLayerDefn()) + ": name one with columns.radius_m or diameter_m)"
                     : ": its '" + io::printable(columns.radius_m + columns.diameter_m) + "' cell is empty") +
                " and no default radius_m");
          world::Cylinder c;
          c.id = id;
          c.center = part.enu ? Vec2(part.xy[0].first, part.xy[0].second)
                              : to_frame(part.xy[0].first, part.xy[0].second, to_wgs84.get(), frame, where);
          c.radius = radius.value_or(source.radius_m.value_or(0));
          c.height = height.value_or(source.height_m.value_or(0));
          c.severity = severity;
          if (!r_range.contains(c.radius) || !h_range.contains(c.height) || !s_range.contains(c.severity))
            throw std::runtime_error(named + ": expected radius_m in " + interval_text(r_range) + ", height_m in " +
                                     interval_text(h_range) + ", severity in " + interval_text(s_range));
          if (blank_height) out.blank_height.push_back(c.id);
          if (blank_radius) out.blank_radius.push_back(c.id);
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

}  // namespace uavplan::geodata
