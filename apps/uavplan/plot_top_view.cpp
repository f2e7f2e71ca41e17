// The top view: the field as a map. Drawn at one scale in x and y, sized to
// the field so that little of it is blank, with a scale bar and a north
// arrow in a strip below the field, lat/lon ticks on geodetic missions, the
// terrain shaded where it is not flat, and numbered waypoints whose labels
// are placed clear of each other and of the path.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gnuplot.hpp"
#include "plot_scripts.hpp"
#include "uavplan/geometry/polygon.hpp"
#include "uavplan/io/printable.hpp"

namespace uavplan::cli::plot {

namespace {

constexpr double kMinCirclePixels = 3;      // a tree's margin, in pixels of radius, to be drawn as a circle
constexpr std::size_t kMaxNamedTrees = 80;  // more: the names would hide the field
constexpr double kSameLabelPx = 9;          // waypoints this close (pixels) share one label
// What a no-fly zone's dashed outline is: the margin the planner keeps (margin_m, never under r_safe).
constexpr const char* kZoneMarginTitle = "no-fly margin (kept by the planner)";

// Pixel layout of the canvas (PNG pixels; the SVG has the same numbers).
constexpr int kWidth = 1000, kMinWidth = 640;
constexpr int kMaxPlotHeight = 860, kMinPlotHeight = 280;
constexpr int kStripPx = 62;  // below the field: scale bar and north arrow
constexpr int kLeftPx = 70, kTitlePx = 40, kAxisBelowPx = 46, kKeyRowPx = 19;
constexpr double kKeyCharPx = 11, kKeySamplePx = 70;  // a key entry as gnuplot sizes it: text at 11 pt, sample

struct View {
  double x_lo, x_hi, y_lo, y_hi;  // the plotted range, metres
  double field_y_lo;              // where the strip ends and the field begins
  double mpp;                     // metres per pixel
  int width, height, left, right, top, bottom;
  int key_rows;
};

struct Box {
  double cx, cy, hw, hh;
  [[nodiscard]] bool overlaps(const Box& o) const {
    return std::abs(cx - o.cx) < hw + o.hw && std::abs(cy - o.cy) < hh + o.hh;
  }
};

// Whether segment a-b meets the box (slab clipping).
bool crosses(const Box& box, const Vec2& a, const Vec2& b) {
  double t0 = 0, t1 = 1;
  const Vec2 d = b - a;
  for (int axis = 0; axis < 2; ++axis) {
    const double lo = (axis ? box.cy - box.hh : box.cx - box.hw), hi = (axis ? box.cy + box.hh : box.cx + box.hw);
    const double p = a[axis], v = d[axis];
    if (std::abs(v) < 1e-12) {
      if (p < lo || p > hi) return false;
      continue;
    }
    double u0 = (lo - p) / v, u1 = (hi - p) / v;
    if (u0 > u1) std::swap(u0, u1);
    t0 = std::max(t0, u0);
    t1 = std::min(t1, u1);
    if (t0 > t1) return false;
  }
  return true;
}

View layout(const mission::Mission& m, const std::vector<PlottedPath>& paths, const std::vector<std::string>& key) {
  const auto& area = m.world.area;
  double x0 = area.x_min_m, x1 = area.x_max_m, y0 = area.y_min_m, y1 = area.y_max_m;
  for (const auto& p : paths)
    for (const Vec3& v : p.path) {
      x0 = std::min(x0, v.x()), x1 = std::max(x1, v.x());
      y0 = std::min(y0, v.y()), y1 = std::max(y1, v.y());
    }
  const double pad = 0.025 * std::max(x1 - x0, y1 - y0);
  x0 -= pad, x1 += pad, y0 -= pad, y1 += pad;
  View v{};
  v.left = kLeftPx;
  v.right = (m.geo ? 92 : 28) + (m.world.terrain.is_flat() ? 0 : 96);
  v.top = kTitlePx + (m.geo ? 22 : 0);
  int plot_w = kWidth - v.left - v.right;
  v.mpp = (x1 - x0) / plot_w;
  double plot_h = (y1 - y0) / v.mpp + kStripPx;
  if (plot_h > kMaxPlotHeight) {  // a tall field: narrower, not taller
    plot_h = kMaxPlotHeight;
    v.mpp = (y1 - y0) / (plot_h - kStripPx);
    plot_w = static_cast<int>(std::lround((x1 - x0) / v.mpp));
    if (plot_w < kMinWidth - v.left - v.right) {
      plot_w = kMinWidth - v.left - v.right;
      const double grow = 0.5 * (plot_w * v.mpp - (x1 - x0));
      x0 -= grow, x1 += grow;
    }
  } else if (plot_h < kMinPlotHeight) {  // a long thin strip: show more ground around it
    const double grow = 0.5 * (kMinPlotHeight - plot_h) * v.mpp;
    y0 -= grow, y1 += grow;
    plot_h = kMinPlotHeight;
  }
  v.width = plot_w + v.left + v.right;
  // The key below the plot: as many columns as its widest entry allows.
  std::size_t widest = 1;
  for (const auto& entry : key) widest = std::max(widest, entry.size());
  const double entry_px = kKeyCharPx * static_cast<double>(widest) + kKeySamplePx;
  const int columns = std::clamp(static_cast<int>((v.width - 40) / entry_px), 1, 4);
  const int entries = static_cast<int>(key.size());
  const int rows = (entries + columns - 1) / columns;
  v.key_rows = rows;
  v.bottom = kAxisBelowPx + rows * kKeyRowPx + 6;
  v.height = static_cast<int>(std::lround(plot_h)) + v.top + v.bottom;
  v.x_lo = x0, v.x_hi = x0 + plot_w * v.mpp;
  v.field_y_lo = y0;
  v.y_lo = y0 - kStripPx * v.mpp;
  v.y_hi = v.y_lo + plot_h * v.mpp;
  return v;
}

// Degrees as a tick label: 109.1147°E, 12.2333°N.
std::string degrees(double value, double step, bool latitude) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  char text[48];
  std::snprintf(text, sizeof text, "%.*f°%s", decimals, std::abs(value),
                latitude ? (value >= 0 ? "N" : "S") : (value >= 0 ? "E" : "W"));
  return text;
}

// set x2tics / y2tics at round longitudes and latitudes.
std::string geodetic_tics(const mission::Mission& m, const View& v) {
  const auto& geo = *m.geo;
  const double x_mid = 0.5 * (v.x_lo + v.x_hi), y_mid = 0.5 * (v.field_y_lo + v.y_hi);
  const double lon_lo = geo.to_geodetic({v.x_lo, y_mid, 0}).lon_deg,
               lon_hi = geo.to_geodetic({v.x_hi, y_mid, 0}).lon_deg;
  const double lat_lo = geo.to_geodetic({x_mid, v.field_y_lo, 0}).lat_deg;
  const double lat_hi = geo.to_geodetic({x_mid, v.y_hi, 0}).lat_deg;
  const double lat_mid = geo.to_geodetic({x_mid, y_mid, 0}).lat_deg,
               lon_mid = geo.to_geodetic({x_mid, y_mid, 0}).lon_deg;
  std::ostringstream s;
  const double lon_step = nice_step(lon_hi - lon_lo, 5), lat_step = nice_step(lat_hi - lat_lo, 5);
  std::string tics;
  for (double lon = std::ceil(lon_lo / lon_step) * lon_step; lon <= lon_hi; lon += lon_step)
    tics += (tics.empty() ? "" : ", ") + gnuplot_quote(degrees(lon, lon_step, false)) + " " +
            num(geo.to_enu(lat_mid, lon).x());
  s << "set x2range [" << num(v.x_lo) << ":" << num(v.x_hi) << "]\nset x2tics out nomirror (" << tics << ")\n";
  tics.clear();
  for (double lat = std::ceil(lat_lo / lat_step) * lat_step; lat <= lat_hi; lat += lat_step)
    tics += (tics.empty() ? "" : ", ") + gnuplot_quote(degrees(lat, lat_step, true)) + " " +
            num(geo.to_enu(lat, lon_mid).y());
  s << "set y2range [" << num(v.y_lo) << ":" << num(v.y_hi) << "]\nset y2tics out nomirror (" << tics << ")\n"
    << "set xtics nomirror\nset ytics nomirror\n";
  return s.str();
}

// The scale bar (two halves, black and white) and the north arrow, in the
// strip below the field.
std::string scale_and_north(const View& v) {
  const double length = nice_step(v.x_hi - v.x_lo, 5);
  const double x = v.x_lo + 14 * v.mpp, y = v.y_lo + 14 * v.mpp, h = 7 * v.mpp;
  std::ostringstream s;
  s << "set object 1 rect from " << num(x) << "," << num(y) << " to " << num(x + length / 2) << "," << num(y + h)
    << " fc rgb 'black' fs solid 1 border lc rgb 'black' front\n"
    << "set object 2 rect from " << num(x + length / 2) << "," << num(y) << " to " << num(x + length) << ","
    << num(y + h) << " fc rgb 'white' fs solid 1 border lc rgb 'black' front\n"
    << "set label 1 '0' at " << num(x) << "," << num(y + h + 10 * v.mpp) << " center front\n"
    << "set label 2 '" << num(length) << " m' at " << num(x + length) << "," << num(y + h + 10 * v.mpp)
    << " center front\n";
  const double ax = v.x_hi - 22 * v.mpp;
  s << "set arrow 1 from " << num(ax) << "," << num(v.y_lo + 8 * v.mpp) << " to " << num(ax) << ","
    << num(v.y_lo + 40 * v.mpp) << " head filled size screen 0.012,25 lw 2 lc rgb 'black' front\n"
    << "set label 3 'N' at " << num(ax) << "," << num(v.y_lo + 50 * v.mpp) << " center front font ',12'\n";
  return s.str();
}

// The wind (cost-model.md 4d), in the strip below the field left of the
// north arrow: an arrow the way the air moves, its speed and where from.
std::string wind_arrow(const mission::Mission& m, const View& v) {
  if (!(m.wind.speed_mps > 0)) return "";
  const Vec3 w = m.wind.velocity() / m.wind.speed_mps;
  const std::string text = num(m.wind.speed_mps) + " m/s from " + num(m.wind.from_deg) + " deg";
  // Its label's right edge 18 px left of the north arrow's 'N' (issue 31: it sat over it).
  const double label_half_px = 4.4 * static_cast<double>(text.size()) + 3;
  const double cx = v.x_hi - (22 + 18 + label_half_px) * v.mpp, cy = v.y_lo + 26 * v.mpp, half = 16 * v.mpp;
  std::ostringstream s;
  s << "set arrow 2 from " << num(cx - half * w.x()) << "," << num(cy - half * w.y()) << " to "
    << num(cx + half * w.x()) << "," << num(cy + half * w.y())
    << " head filled size screen 0.012,25 lw 3 lc rgb '#1565c0' front\n"
    << "set label 4 " << gnuplot_quote(text) << " at " << num(cx) << "," << num(v.y_lo + 50 * v.mpp)
    << " center front tc rgb '#1565c0' noenhanced\n";
  return s.str();
}

// The place for a label of half-size hw x hh at `p`: the first of a ring
// of places around it, `out_dir` first, that overlaps no other label
// (`taken`), no segment of `path` and no tree's margin.
Box label_place(const mission::Mission& m, const Path& path, const View& v, const std::vector<Box>& taken,
                const Vec2& p, const Vec2& out_dir, double hw, double hh) {
  const double r_safe = m.vehicle.safety_radius_m;
  Box best{p.x(), p.y() + 12 * v.mpp, hw, hh};
  double best_score = 1e300;
  for (const double gap : {6.0, 14.0, 24.0})
    for (const int turn : {0, 1, -1, 2, -2, 3, -3, 4}) {
      const double a = std::atan2(out_dir.y(), out_dir.x()) + turn * M_PI / 4;
      const Vec2 d(std::cos(a), std::sin(a));
      const double reach = std::abs(d.x()) * hw + std::abs(d.y()) * hh + gap * v.mpp;
      const Box b{p.x() + reach * d.x(), p.y() + reach * d.y(), hw, hh};
      double score = 0.01 * gap;  // near the point is better, all else equal
      for (const Box& t : taken) score += b.overlaps(t) ? 100 : 0;
      for (std::size_t j = 0; j + 1 < path.size(); ++j)
        score += crosses(b, path[j].head<2>(), path[j + 1].head<2>()) ? 30 : 0;
      if (b.cx - hw < v.x_lo || b.cx + hw > v.x_hi || b.cy - hh < v.field_y_lo || b.cy + hh > v.y_hi) score += 200;
      for (const auto& c : m.world.obstacles)
        if (std::abs(c.center.x() - b.cx) < hw + c.radius + r_safe &&
            std::abs(c.center.y() - b.cy) < hh + c.radius + r_safe)
          score += 2;
      if (score < best_score) best_score = score, best = b;
      if (score < 1) break;
    }
  return best;
}

double label_half_width(const std::string& text, const View& v) {
  return (3.2 * static_cast<double>(text.size()) + 3) * v.mpp;
}

// Labels for the plan's waypoints (1 .. N) and for start and goal, each
// where label_place() puts it (`taken`: the trees' names). `goal_too`: the
// path is a sortie that flies home and a later one ends at the goal, which
// gets its own label.
std::string waypoint_labels(const mission::Mission& m, const Path& path, const View& v, std::vector<Box> taken,
                            bool goal_too) {
  // The end is "goal" where it is the mission's goal; a sortie that flies
  // home ends at the start, labelled already (it said "goal" there).
  const bool ends_home = path.size() > 1 && (path.back() - m.start).norm() < 1e-6 && (m.goal - m.start).norm() > 1e-6;
  const auto name = [&](std::size_t i) {
    return i == 0                ? std::string("start")
           : i + 1 < path.size() ? std::to_string(i)
           : ends_home           ? std::string("back to start")
                                 : std::string("goal");
  };
  std::ostringstream out;
  // Waypoints within a few pixels of the first of their run share one label
  // ("2-4", "10, goal"): labels of their own stacked up as "3 2 4" (issue 31).
  for (std::size_t first = 0; first < path.size();) {
    std::size_t last = first;
    while (last + 1 < path.size() && (path[last + 1] - path[first]).head<2>().norm() < kSameLabelPx * v.mpp) ++last;
    const std::string text = last == first       ? name(first)
                             : last == first + 1 ? name(first) + ", " + name(last)
                                                 : name(first) + "-" + name(last);
    Vec2 p = Vec2::Zero();
    for (std::size_t i = first; i <= last; ++i) p += path[i].head<2>();
    p /= static_cast<double>(last - first + 1);
    const std::size_t i = first;
    // First choice: away from the corner (the outward bisector), else across the path.
    Vec2 out_dir(0, 1);
    Vec2 sum = Vec2::Zero();
    if (first > 0) sum += (path[first - 1].head<2>() - p).normalized();
    if (last + 1 < path.size()) sum += (path[last + 1].head<2>() - p).normalized();
    if (sum.norm() > 1e-6)
      out_dir = -sum.normalized();
    else if (path.size() > 1) {
      const Vec2 d = (path[std::min(last + 1, path.size() - 1)] - path[i == 0 ? 0 : i - 1]).head<2>().normalized();
      out_dir = {-d.y(), d.x()};
    }
    const Box best = label_place(m, path, v, taken, p, out_dir, label_half_width(text, v), 7 * v.mpp);
    taken.push_back(best);
    out << num(best.cx) << " " << num(best.cy) << " \"" << text << "\"\n";
    first = last + 1;
  }
  if (goal_too && ends_home) {
    const Box goal =
        label_place(m, path, v, taken, m.goal.head<2>(), Vec2(0, 1), label_half_width("goal", v), 7 * v.mpp);
    out << num(goal.cx) << " " << num(goal.cy) << " \"goal\"\n";
  }
  return out.str();
}

// The trees' ids (the names every message uses) below each tree, where
// there are few enough to read and they are drawn as circles; their boxes
// go to `boxes` so that no waypoint label lands on one. As data for
// gnuplot's labels, each quoted, its quotes and backslashes dropped.
std::string tree_names(const mission::Mission& m, const View& v, bool circles, std::vector<Box>& boxes) {
  if (!circles || m.world.obstacles.size() > kMaxNamedTrees) return "";
  std::ostringstream out;
  for (const auto& c : m.world.obstacles) {
    const std::string name = data_text(c.id);
    if (name.size() <= 2) continue;
    const double hw = (2.8 * static_cast<double>(name.size() - 2) + 2) * v.mpp, hh = 5 * v.mpp;
    const Box b{c.center.x(), c.center.y() - (c.radius + m.vehicle.safety_radius_m) - hh - 2 * v.mpp, hw, hh};
    boxes.push_back(b);
    out << num(b.cx) << " " << num(b.cy) << " " << name << "\n";
  }
  return out.str();
}

// The terrain as an image (elevations AMSL where the mission has a reference).
std::string terrain_image(const mission::Mission& m, const View& v) {
  constexpr int kCells = 160;
  const double offset = m.geo ? m.geo->ref_alt_m() : 0;
  std::ostringstream s;
  for (int j = 0; j <= kCells; ++j) {
    const double y = v.field_y_lo + (v.y_hi - v.field_y_lo) * j / kCells;
    for (int i = 0; i <= kCells; ++i) {
      const double x = v.x_lo + (v.x_hi - v.x_lo) * i / kCells;
      s << num(x) << " " << num(y) << " " << num(m.world.terrain.height_at(x, y) + offset) << "\n";
    }
    s << "\n";
  }
  return s.str();
}

}  // namespace

Script top_view(const std::string& dir, const mission::Mission& m, const std::vector<PlottedPath>& paths) {
  const double r_safe = m.vehicle.safety_radius_m;
  const bool hill = !m.world.terrain.is_flat();
  std::vector<std::string> key{"field", "trees", "safety margin (r + r_{safe})", "start, goal"};
  const bool any_building =
      std::any_of(m.world.prisms.begin(), m.world.prisms.end(), [](const auto& b) { return !b.no_fly; });
  const bool any_zone =
      std::any_of(m.world.prisms.begin(), m.world.prisms.end(), [](const auto& b) { return b.no_fly; });
  if (any_zone) key.insert(key.begin() + 3, {"no-fly zones", kZoneMarginTitle});
  if (any_building) key.insert(key.begin() + 3, {"buildings", "building safety margin (r_{safe})"});
  for (const auto& p : paths) key.push_back(p.label.substr(0, 200));
  const View v = layout(m, paths, key);

  std::ostringstream trees, outline, marks;
  for (const auto& c : m.world.obstacles)
    trees << num(c.center.x()) << " " << num(c.center.y()) << " " << num(c.radius) << " " << num(c.radius + r_safe)
          << "\n";
  const auto polygon = m.world.area.outline();
  for (const Vec2& p : polygon) outline << num(p.x()) << " " << num(p.y()) << "\n";
  outline << num(polygon.front().x()) << " " << num(polygon.front().y()) << "\n";
  marks << num(m.start.x()) << " " << num(m.start.y()) << "\n" << num(m.goal.x()) << " " << num(m.goal.y()) << "\n";
  write_plot_data(dir, "trees.dat", trees.str().empty() ? "0 0 0 0\n" : trees.str());
  // Buildings and no-fly zones: each footprint a closed ring, and the
  // outline the planner keeps clear (the footprint widened by r_safe, a
  // zone's by its margin_m: what the checks keep, offset edges and arcs).
  std::ostringstream buildings, margins, zones, zone_margins;
  for (const auto& b : m.world.prisms) {
    std::ostringstream& shape = b.no_fly ? zones : buildings;
    std::ostringstream& keep = b.no_fly ? zone_margins : margins;
    const auto& f = b.footprint;
    for (std::size_t i = 0; i <= f.size(); ++i)
      shape << num(f[i % f.size()].x()) << " " << num(f[i % f.size()].y()) << "\n";
    shape << "\n";
    const auto ring = geometry::widened_outline(f, r_safe + b.buffer_m);
    for (std::size_t i = 0; i <= ring.size(); ++i)
      keep << num(ring[i % ring.size()].x()) << " " << num(ring[i % ring.size()].y()) << "\n";
    keep << "\n";
  }
  if (!buildings.str().empty()) {
    write_plot_data(dir, "buildings.dat", buildings.str());
    write_plot_data(dir, "building-margins.dat", margins.str());
  }
  if (!zones.str().empty()) {
    write_plot_data(dir, "no-fly.dat", zones.str());
    write_plot_data(dir, "no-fly-margins.dat", zone_margins.str());
  }
  write_plot_data(dir, "area.dat", outline.str());
  write_plot_data(dir, "marks.dat", marks.str());
  for (std::size_t i = 0; i < paths.size(); ++i) {
    std::ostringstream xy;
    for (const Vec3& p : paths[i].path) xy << num(p.x()) << " " << num(p.y()) << "\n";
    write_plot_data(dir, "path" + std::to_string(i) + ".dat", xy.str());
  }
  double largest = 0;
  for (const auto& c : m.world.obstacles) largest = std::max(largest, c.radius + r_safe);
  const bool circles = largest >= kMinCirclePixels * v.mpp;
  std::vector<Box> named;
  const std::string names = tree_names(m, v, circles, named);
  if (!names.empty()) write_plot_data(dir, "tree-names.dat", names);
  // A first sortie that flies home leaves the goal to a later one: labelled too.
  const bool goal_later = std::any_of(paths.begin() + (paths.empty() ? 0 : 1), paths.end(), [&](const PlottedPath& p) {
    return p.follows && !p.path.empty() && (p.path.back() - m.goal).norm() < 1e-6;
  });
  write_plot_data(dir, "labels.dat", paths.empty() ? "" : waypoint_labels(m, paths.front().path, v, named, goal_later));
  if (hill) write_plot_data(dir, "terrain.dat", terrain_image(m, v));

  std::ostringstream s;
  s << "set title " << gnuplot_quote("Top view: " + m.name) << " noenhanced\n"
    << "set lmargin at screen " << num(static_cast<double>(v.left) / v.width) << "\nset rmargin at screen "
    << num(1 - static_cast<double>(v.right) / v.width) << "\nset tmargin at screen "
    << num(1 - static_cast<double>(v.top) / v.height) << "\nset bmargin at screen "
    << num(static_cast<double>(v.bottom) / v.height) << "\n"
    << "set xrange [" << num(v.x_lo) << ":" << num(v.x_hi) << "]\nset yrange [" << num(v.y_lo) << ":" << num(v.y_hi)
    << "]\nset xlabel 'east (m)' offset 0,0.5\nset ylabel 'north (m)'\nset grid lc rgb '#dddddd' lw 1\n"
    << "set key at screen 0.5," << num(static_cast<double>(v.bottom - kAxisBelowPx) / v.height)
    << " center top vertical maxrows " << v.key_rows << " width 1 samplen 2.5\n";
  if (m.geo) s << geodetic_tics(m, v);
  s << scale_and_north(v) << wind_arrow(m, v);
  if (hill)
    s << "set palette defined (0 '#f3efe6', 1 '#d9c7a7', 2 '#a88f6a')\nset cblabel 'terrain (m"
      << (m.geo ? " AMSL" : "") << ")'\nset colorbox user origin screen "
      << num(1 - (v.right - (m.geo ? 80.0 : 14.0)) / v.width) << "," << num(static_cast<double>(v.bottom) / v.height)
      << " size screen " << num(14.0 / v.width) << ","
      << num((v.height - v.top - v.bottom) / static_cast<double>(v.height)) << "\n";
  else
    s << "unset colorbox\n";

  // Trees as circles (trunk and safety margin) when they are large enough
  // to see as circles; where the largest margin is under 3 pixels in
  // radius, dots. (A circle is a polyline in gnuplot's SVG, some 2.8 kB
  // each: 3,000 trees on a 1 km field made a 17 MB SVG, a 17 MB report and
  // half of a plan's time; 20,000 trees a 114 MB page.)
  std::vector<std::string> layers;
  if (hill) layers.push_back("'terrain.dat' using 1:2:3 with image notitle");
  layers.push_back("'area.dat' with lines lw 2 lc rgb '#424242' title 'field'");
  if (!m.world.obstacles.empty()) {
    if (circles)
      layers.push_back(
          "'trees.dat' using 1:2:3 with circles fill solid 0.75 noborder lc rgb '#2e7d32' title 'trees', "
          "'trees.dat' using 1:2:4 with circles fill empty lc rgb '#43a047' dt 2 title 'safety margin (r + r_{safe})'");
    else
      layers.push_back("'trees.dat' using 1:2 with points pt 7 ps 0.15 lc rgb '#2e7d32' title 'trees (dots)'");
  }
  if (any_building)
    layers.push_back(
        "'buildings.dat' with filledcurves closed fill solid 0.6 noborder lc rgb '#8d6e63' title 'buildings', "
        "'building-margins.dat' with lines dt 2 lc rgb '#6d4c41' title 'building safety margin (r_{safe})'");
  if (any_zone)
    layers.push_back(
        "'no-fly.dat' with filledcurves closed fill pattern 4 lc rgb '#c62828' title 'no-fly zones', "
        "'no-fly-margins.dat' with lines dt 2 lc rgb '#c62828' title '" +
        std::string(kZoneMarginTitle) + "'");
  for (std::size_t i = 0; i < paths.size(); ++i)
    layers.push_back(paths[i].path.size() < 2 ? legend_only(i, paths[i].label)
                                              : "'path" + std::to_string(i) + ".dat' with linespoints lw " +
                                                    (i ? "1.5" : "2.5") + " pt 7 ps 0.7 lc rgb '" + colour(i) +
                                                    "' title " + gnuplot_quote(paths[i].label) + " noenhanced");
  if (!names.empty())
    layers.push_back("'tree-names.dat' using 1:2:3 with labels font ',7' tc rgb '#1b5e20' noenhanced notitle");
  layers.push_back("'marks.dat' using 1:2 with points pt 5 ps 1.4 lc rgb 'black' title 'start, goal'");
  if (!paths.empty())
    layers.push_back("'labels.dat' using 1:2:3 with labels font ',9' tc rgb '" + colour(0) + "' notitle");
  s << plot_command(layers);
  return {s.str(), {v.width, v.height}};
}

}  // namespace uavplan::cli::plot
