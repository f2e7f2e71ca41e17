#include "uavplan/io/speed_commands.hpp"

#include <cmath>

namespace uavplan::io {

namespace {
double horizontal_fraction(const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double length = d.norm();
  return length > 0 ? d.head<2>().norm() / length : 0.0;
}
}  // namespace

std::vector<std::optional<double>> speed_commands(const Path& path, const std::vector<double>& speeds_mps) {
  std::vector<std::optional<double>> out(path.size() > 1 ? path.size() - 1 : 0);
  std::optional<double> last;
  for (std::size_t j = 0; j < out.size() && j < speeds_mps.size(); ++j) {
    const double fraction = horizontal_fraction(path[j], path[j + 1]);
    if (!(fraction > 1e-9) || !(speeds_mps[j] > 0)) continue;
    // Down, not to the nearest: the file never commands more than was planned.
    const double h = std::floor(speeds_mps[j] * fraction / kSpeedResolutionMps + 1e-9) * kSpeedResolutionMps;
    if (!(h > 0) || (last && *last == h)) continue;
    out[j] = last = h;
  }
  return out;
}

std::vector<double> speeds_from_commands(const Path& path, const std::vector<std::optional<double>>& commanded,
                                         double fallback, double vertical) {
  std::vector<double> out;
  std::optional<double> in_force;
  for (std::size_t j = 0; j + 1 < path.size(); ++j) {
    if (j < commanded.size() && commanded[j]) in_force = commanded[j];
    const double fraction = horizontal_fraction(path[j], path[j + 1]);
    if (!(fraction > 1e-9))
      out.push_back(vertical);
    else
      out.push_back(in_force ? *in_force / fraction : fallback);
  }
  return out;
}

}  // namespace uavplan::io
