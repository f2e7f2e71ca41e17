#pragma once
// How uavplan opens geodata through GDAL, for the readers of obstacles and
// DEMs (not part of the library's interface): GDAL set up as a reader of
// local files only, the drivers allowed, a deadline on every read, and
// GDAL's message in each error.
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace uavplan::geodata {

// The drivers uavplan opens geodata with, and no other (no VRT, no
// network, no database connection strings).
inline constexpr const char* kRasterDrivers[] = {"GTiff", "SRTMHGT", "AAIGrid", nullptr};
inline constexpr const char* kVectorDrivers[] = {"CSV", "GeoJSON", "KML", "LIBKML", "GPKG", nullptr};

/// GDAL registered once, with Python in VRTs, sidecars and listings off.
void init_gdal();

/// An error naming `file`, with GDAL's last message.
[[noreturn]] void fail(const std::string& file, const std::string& what);

/// The absolute path of `file` to give GDAL: a regular file within its size
/// budget, no /vsi path, no sidecar that is not a regular file.
std::string local_file(const std::string& file);

/// WGS 84 with longitude first.
OGRSpatialReference wgs84();

struct GdalClose {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using Dataset = std::unique_ptr<GDALDataset, GdalClose>;

/// When the allow-list opened nothing: refuses a GDAL virtual dataset (a
/// VRT raster or an OGR VRT) saying that it is refused on purpose, what is
/// read instead and how to convert it; returns for any other file.
/// `kind` is GDAL_OF_RASTER or GDAL_OF_VECTOR.
void refuse_virtual(const std::string& local, const std::string& file, unsigned kind);

/// Refuses a GeoPackage whose layers are views.
void refuse_views(GDALDataset& ds, const std::string& file);

// GDAL cannot be interrupted: a read that has not ended within
// kMaxGeodataReadS (a file no budget above caught) ends the process with one
// clear line and exit 2, rather than hanging it (issue 18).
class ReadDeadline {
 public:
  explicit ReadDeadline(const std::string& file);
  ~ReadDeadline();
  ReadDeadline(const ReadDeadline&) = delete;
  ReadDeadline& operator=(const ReadDeadline&) = delete;

 private:
  std::mutex mutex_;
  std::condition_variable ended_;
  bool done_ = false;
  std::thread watch_;  // last: started once the others exist
};

}  // namespace uavplan::geodata
