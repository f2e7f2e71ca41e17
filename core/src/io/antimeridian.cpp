#include "uavplan/io/antimeridian.hpp"

#include <algorithm>
#include <cmath>

namespace uavplan::io {

namespace {

// Which copy of [-180, 180) an unwrapped longitude lies in (0 for the
// world itself); +180 itself is the world's, not the next copy's.
int sheet_of(double lon) { return lon == 180 ? 0 : static_cast<int>(std::floor((lon + 180) / 360)); }

LonLat toward(const LonLat& a, const LonLat& b, double lon) {
  const double f = (lon - a[0]) / (b[0] - a[0]);
  return {lon, a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2])};
}

LonLat on_sheet(LonLat p, int sheet) {
  p[0] -= 360.0 * sheet;
  return p;
}

// In continuous longitudes a crossing shows as leaving [-180, 180].
bool crosses(const std::vector<LonLat>& unwrapped_points) {
  return std::any_of(unwrapped_points.begin(), unwrapped_points.end(),
                     [](const LonLat& p) { return p[0] < -180 || p[0] > 180; });
}

// The ring's part with lon >= x (`keep_above`) or lon <= x
// (Sutherland-Hodgman against one line), open: not closed again.
std::vector<LonLat> clip(const std::vector<LonLat>& ring, double x, bool keep_above) {
  std::vector<LonLat> out;
  const auto inside = [&](const LonLat& p) { return keep_above ? p[0] >= x : p[0] <= x; };
  for (std::size_t i = 0; i + 1 < ring.size(); ++i) {
    const LonLat &a = ring[i], &b = ring[i + 1];
    if (inside(a)) out.push_back(a);
    if (inside(a) != inside(b)) out.push_back(toward(a, b, x));
  }
  return out;
}

}  // namespace

std::vector<LonLat> continuous_longitudes(const std::vector<LonLat>& points) {
  std::vector<LonLat> out = points;
  for (std::size_t i = 1; i < out.size(); ++i) {
    const double step = out[i][0] - out[i - 1][0];
    out[i][0] -= 360 * std::round(step / 360);
  }
  return out;
}

std::vector<std::vector<LonLat>> cut_line_at_antimeridian(const std::vector<LonLat>& line) {
  const std::vector<LonLat> u = continuous_longitudes(line);
  if (!crosses(u)) return {line};
  std::vector<std::vector<LonLat>> parts(1);
  int sheet = sheet_of(u.front()[0]);
  parts.back().push_back(on_sheet(u.front(), sheet));
  for (std::size_t i = 1; i < u.size(); ++i) {
    const int next = sheet_of(u[i][0]);
    if (next != sheet) {  // the edge meets the boundary between the two copies
      const double boundary = -180 + 360.0 * std::max(sheet, next);
      const LonLat meet = toward(u[i - 1], u[i], boundary);
      parts.back().push_back(on_sheet(meet, sheet));
      parts.emplace_back().push_back(on_sheet(meet, next));
      sheet = next;
    }
    parts.back().push_back(on_sheet(u[i], sheet));
  }
  return parts;
}

std::vector<std::vector<LonLat>> cut_ring_at_antimeridian(const std::vector<LonLat>& ring) {
  const std::vector<LonLat> u = continuous_longitudes(ring);
  if (ring.size() < 4 || !crosses(u)) return {ring};
  int lo = sheet_of(u.front()[0]), hi = lo;
  for (const LonLat& p : u) lo = std::min(lo, sheet_of(p[0])), hi = std::max(hi, sheet_of(p[0]));
  std::vector<std::vector<LonLat>> parts;
  for (int s = lo; s <= hi; ++s) {
    std::vector<LonLat> part = clip(u, -180 + 360.0 * s, true);
    if (part.size() >= 3) part.push_back(part.front());
    part = part.size() >= 4 ? clip(part, 180 + 360.0 * s, false) : std::vector<LonLat>{};
    if (part.size() < 3) continue;  // this copy holds no area of it
    for (LonLat& p : part) p = on_sheet(p, s);
    part.push_back(part.front());
    parts.push_back(std::move(part));
  }
  return parts;
}

}  // namespace uavplan::io
