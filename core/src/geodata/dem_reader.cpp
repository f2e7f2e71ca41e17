#include "uavplan/geodata/geodata.hpp"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_vsi.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "gdal_access.hpp"
#include "uavplan/io/number_text.hpp"
#include "uavplan/io/printable.hpp"
#include "uavplan/mission/limits.hpp"
#include "uavplan/mission/parameters.hpp"

namespace uavplan::geodata {

namespace {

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
  if (!ds) {
    refuse_virtual(local, file, GDAL_OF_RASTER);
    fail(file, "not a raster uavplan reads (it reads GeoTIFF, SRTM .hgt and ESRI ASCII grids)");
  }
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
