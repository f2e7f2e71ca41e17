#include "gdal_access.hpp"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <ogrsf_frmts.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "uavplan/io/printable.hpp"
#include "uavplan/mission/limits.hpp"

namespace uavplan::geodata {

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

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  std::string gdal = CPLGetLastErrorMsg();
  if (gdal.size() > 160) gdal = gdal.substr(0, 160) + "...";
  throw std::runtime_error(io::printable(file) + ": " + what +
                           (gdal.empty() ? "" : " (GDAL: " + io::printable(gdal) + ")"));
}

void refuse_virtual(const std::string& local, const std::string& file, unsigned kind) {
  // Identified only by the drivers named (their Identify reads the first
  // bytes GDAL already holds): the VRT drivers are never used to open.
  const char* const virtual_drivers[] = {"VRT", "OGR_VRT", nullptr};
  GDALDriverH driver = GDALIdentifyDriverEx(local.c_str(), kind, virtual_drivers, nullptr);
  if (!driver) return;
  const bool raster = std::string(GDALGetDescription(driver)) == "VRT";
  throw std::runtime_error(
      io::printable(file) + ": a GDAL virtual " + (raster ? "raster" : "vector layer") +
      " (VRT), refused on purpose: a VRT can open other files (any path, a URL, a database) in uavplan's name; " +
      (raster ? "uavplan reads GeoTIFF, SRTM .hgt and ESRI ASCII grids: gdal_translate " + io::printable(file) +
                    " dem.tif makes a GeoTIFF of it"
              : "uavplan reads CSV, GeoJSON, KML and GeoPackage: ogr2ogr -f GPKG obstacles.gpkg " +
                    io::printable(file) + " makes a GeoPackage of it"));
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

ReadDeadline::ReadDeadline(const std::string& file)
    : watch_([this, shown = io::printable(file)] {
        std::unique_lock lock(mutex_);
        const auto budget = std::chrono::duration<double>(mission::limits::kMaxGeodataReadS);
        if (!ended_.wait_for(lock, budget, [this] { return done_; })) {
          std::fprintf(stderr, "uavplan: %s: reading it took more than %.0f s: refused\n", shown.c_str(),
                       mission::limits::kMaxGeodataReadS);
          std::_Exit(2);
        }
      }) {}

ReadDeadline::~ReadDeadline() {
  {
    const std::lock_guard lock(mutex_);
    done_ = true;
  }
  ended_.notify_all();
  watch_.join();
}

}  // namespace uavplan::geodata
