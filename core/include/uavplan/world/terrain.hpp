#pragma once
// Terrain height T(x, y) in the ENU frame (cost-model.md, "Frame and path").
#include <istream>
#include <map>
#include <string>
#include <vector>

namespace uavplan::world {

/// A regular grid of elevations in ENU metres, values at cell centres,
/// row 0 at the south edge (the ESRI file's last row).
struct ElevationGrid {
  int cols = 0;
  int rows = 0;
  double x0 = 0;          ///< x of the centre of column 0
  double y0 = 0;          ///< y of the centre of row 0
  double cell_size = 1;   ///< metres
  std::vector<double> z;  ///< rows * cols values, row-major from the south

  [[nodiscard]] double at(int row, int col) const { return z[static_cast<std::size_t>(row * cols + col)]; }
};

/// Flat or gridded terrain. Outside the grid the nearest edge value holds.
class Terrain {
 public:
  /// Flat terrain at `height` (ENU z).
  static Terrain flat(double height);
  /// Gridded terrain; heights already in ENU z.
  static Terrain grid(ElevationGrid grid);

  [[nodiscard]] double height_at(double x, double y) const { return grid_.cols == 0 ? flat_ : bilinear(x, y); }
  [[nodiscard]] bool is_flat() const { return grid_.cols == 0; }
  [[nodiscard]] double flat_height() const { return flat_; }
  [[nodiscard]] const ElevationGrid& elevation_grid() const { return grid_; }

 private:
  [[nodiscard]] double bilinear(double x, double y) const;

  double flat_ = 0;
  ElevationGrid grid_;
};

/// Reads an ESRI ASCII grid (`ncols`, `nrows`, `xllcorner|xllcenter`,
/// `yllcorner|yllcenter`, `cellsize`, optional `NODATA_value`, then rows
/// from north to south) and subtracts `ref_alt_m` from every value.
/// Throws std::runtime_error naming the file and what is wrong.
ElevationGrid read_esri_ascii_grid(const std::string& path, double ref_alt_m);

/// Reads the header of an ESRI ASCII grid from `in`: its "key value" lines,
/// up to the first line that starts with no letter (where `in` is left, at
/// the data). Keys are lowercased. Shared by read_esri_ascii_grid and the
/// DEM reader, so that both refuse the same headers in the same words.
/// Throws std::runtime_error "<shown>:<line>: ..." for a key given twice
/// (in any case), a line that is not one key and one value, or more than
/// 16 header lines.
std::map<std::string, std::string> read_esri_ascii_header(std::istream& in, const std::string& shown);

}  // namespace uavplan::world
