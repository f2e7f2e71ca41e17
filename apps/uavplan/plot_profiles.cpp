// The profiles along the path: altitude over the terrain with the band and
// the trees beside the path, and the power drawn with the battery used.
// Both mark the waypoints (S, 1 .. N, G) on their top axis, as in the top
// view and the report's waypoint table.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "gnuplot.hpp"
#include "plot_scripts.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/cost/energy_model.hpp"
#include "uavplan/world/prism.hpp"
#include "waypoint_table.hpp"

namespace uavplan::cli::plot {

namespace {

// Trees whose trunk edge is this close to the path horizontally are drawn
// in the altitude plot: the ones the path passes beside, not only over.
constexpr double kBesideM = 3.0;

std::string fixed(double v, const char* fmt) {
  char text[64];
  std::snprintf(text, sizeof text, fmt, v);
  return text;
}

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

// One obstacle near the path, in the frame of the altitude plot: `gap(p)`
// is its horizontal distance from p (to a trunk's edge, or to a
// footprint), `nearest` the least over the path. One the path comes within
// r_safe of is "under" it: a box over the stretch of path above it, from
// its base to its top (x y xlow xhigh ylow yhigh). One within kBesideM is
// "beside" it: a stem at the closest approach (x base 0 height gap),
// labelled with the gap.
template <class Gap>
void obstacle_shape(Gap&& gap, const std::string& id, double nearest, double r_safe, double lo, double hi,
                    const std::vector<std::pair<double, Vec3>>& samples, std::ostream& under, std::ostream& beside) {
  if (nearest >= r_safe) {
    double closest_s = 0, closest = std::numeric_limits<double>::infinity();
    for (const auto& [s, p] : samples)
      if (const double d = gap(p); d < closest) closest = d, closest_s = s;
    // Named as every message names it, with its margin beyond r + r_safe (the terminal's figure).
    beside << num(closest_s) << " " << num(lo) << " 0 " << num(hi - lo) << " "
           << data_text(id + " " + fixed(nearest - r_safe, "%.2f"), 40) << "\n";
    return;
  }
  double s0 = NAN, s1 = NAN;
  const auto emit = [&] {
    if (std::isnan(s0)) return;
    under << num(0.5 * (s0 + s1)) << " " << num(0.5 * (lo + hi)) << " " << num(s0) << " " << num(std::max(s1, s0 + 0.2))
          << " " << num(lo) << " " << num(hi) << "\n";
    s0 = s1 = NAN;
  };
  for (const auto& [s, p] : samples) {
    if (gap(p) < r_safe) {
      if (std::isnan(s0)) s0 = s;
      s1 = s;
    } else {
      emit();
    }
  }
  emit();
}

// The trees and buildings near the path (obstacle_shape).
void tree_shapes(const mission::Mission& m, const Path& path, const std::vector<std::pair<double, Vec3>>& samples,
                 double offset, std::string& under, std::string& beside, double& top) {
  const double r_safe = m.vehicle.safety_radius_m;
  std::ostringstream u, b;
  for (const auto& c : m.world.obstacles) {
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j + 1 < path.size(); ++j)
      nearest = std::min(nearest, distance_to_segment(c.center, path[j].head<2>(), path[j + 1].head<2>()));
    if (nearest - c.radius > kBesideM) continue;
    top = std::max(top, c.top_z() + offset);
    obstacle_shape([&](const Vec3& p) { return (p.head<2>() - c.center).norm() - c.radius; }, c.id, nearest - c.radius,
                   r_safe, c.base_z + offset, c.top_z() + offset, samples, u, b);
  }
  for (const auto& w : m.world.prisms) {
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j + 1 < path.size(); ++j)
      nearest = std::min(nearest, world::footprint_distance(w.footprint, path[j].head<2>(), path[j + 1].head<2>()));
    if (nearest > kBesideM) continue;
    top = std::max(top, w.top_z() + offset);
    obstacle_shape([&](const Vec3& p) { return world::footprint_distance(w.footprint, p.head<2>(), p.head<2>()); },
                   w.id, nearest, r_safe, w.base_z + offset, w.top_z() + offset, samples, u, b);
  }
  under = u.str();
  beside = b.str();
}

}  // namespace

Script altitude(const std::string& dir, const mission::Mission& m, const std::vector<PlottedPath>& paths) {
  const double offset = m.geo ? m.geo->ref_alt_m() : 0;
  const auto& terrain = m.world.terrain;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  std::vector<std::string> layers;
  std::ostringstream extra;

  // Sorties flown one after another are drawn so, each from where the one
  // before ended, over the terrain of the whole: the terrain and band were
  // the first sortie's alone, the second drawn over them as if 6 m high.
  Path plan;
  std::vector<double> plan_speeds, x0(paths.size(), 0.0);
  double joined = 0;  // polyline_length(plan), kept as it grows
  for (std::size_t i = 0; i < paths.size(); ++i) {
    if (i > 0 && !paths[i].follows) break;
    const Path& p = paths[i].path;
    if (p.size() < 2) continue;
    x0[i] = joined;
    if (!plan.empty()) joined += (plan.back() - p.front()).norm();
    joined += polyline_length(p);
    if (!plan.empty() && (plan.back() - p.front()).norm() < 1e-9) plan.pop_back();  // the joint at home, once
    plan.insert(plan.end(), p.begin(), p.end());
    std::vector<double> v = paths[i].speeds;
    v.resize(p.size() - 1, m.vehicle.cruise_speed_mps);
    plan_speeds.insert(plan_speeds.end(), v.begin(), v.end());
  }
  // No speeds given (the paper model flies the cruise speed only): none.
  if (std::all_of(paths.begin(), paths.end(), [](const PlottedPath& p) { return p.speeds.empty(); }))
    plan_speeds.clear();
  if (plan.size() >= 2) {
    const auto samples = along(plan, kMaxPlotPoints);
    std::ostringstream profile;
    for (const auto& [s, p] : samples) {
      const double ground = terrain.height_at(p.x(), p.y()) + offset;
      profile << num(s) << " " << num(ground) << " " << num(ground + m.band.min_m) << " " << num(ground + m.band.max_m)
              << "\n";
      lo = std::min(lo, ground), hi = std::max(hi, ground + m.band.max_m);
    }
    write_plot_data(dir, "profile.dat", profile.str());
    std::string under, beside;
    // Gaps measured on the track ArduCopter flies, as the terminal's and the report's are (the corners cut).
    const auto flown = cost::CostModel(m).flown(plan, plan_speeds);
    tree_shapes(m, flown ? flown->track : plan, samples, offset, under, beside, hi);
    layers.push_back("'profile.dat' using 1:2 with filledcurves x1 lc rgb '#bcaaa4' title 'terrain'");
    layers.push_back(
        "'profile.dat' using 1:3:4 with filledcurves fs transparent solid 0.22 noborder lc rgb '#1e88e5' title "
        "'altitude band (" +
        fixed(m.band.min_m, "%g") + " to " + fixed(m.band.max_m, "%g") + " m above the terrain)'");
    if (!beside.empty()) {
      write_plot_data(dir, "trees-beside.dat", beside);
      layers.push_back(
          "'trees-beside.dat' using 1:2:3:4 with vectors nohead lw 4 lc rgb '#81c784' title 'trees within " +
          fixed(kBesideM, "%g") + " m beside the path, trunk to top (label: the tree, m beyond r + r_{safe})'");
      layers.push_back("'trees-beside.dat' using 1:($2 + $4) with points pt 9 ps 1.3 lc rgb '#2e7d32' notitle");
      layers.push_back(
          "'trees-beside.dat' using 1:($2 + $4):5 with labels offset 0,0.9 font ',9' tc rgb '#2e7d32' notitle");
    }
    if (!under.empty()) {
      write_plot_data(dir, "trees-under.dat", under);
      layers.push_back(
          "'trees-under.dat' using 1:2:3:4:5:6 with boxxyerror fs solid 0.8 noborder lc rgb '#1b5e20' title "
          "'trees under the path (within r + r_{safe})'");
    }
    std::vector<double> at;
    for (const auto& row : waypoint_table(m, plan, plan_speeds)) at.push_back(row.distance_m);
    extra << waypoint_axis(samples.back().first, at);
  }
  bool any_bad = false;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    if (paths[i].path.size() < 2) {
      layers.push_back(legend_only(i, paths[i].label));
      continue;
    }
    std::ostringstream alt, bad;
    double worst = 0, length = 0;
    std::pair<double, double> worst_at{0, 0};
    for (const auto& [along_s, p] : along(paths[i].path, kMaxPlotPoints)) {
      const double s = x0[i] + along_s;
      length = s;
      const double z = p.z() + offset, h = p.z() - terrain.height_at(p.x(), p.y());
      alt << num(s) << " " << num(z) << "\n";
      lo = std::min(lo, z), hi = std::max(hi, z);
      if (!(h >= m.band.min_m && h <= m.band.max_m)) {
        bad << num(s) << " " << num(z) << "\n";
        const double by = h < m.band.min_m ? m.band.min_m - h : h - m.band.max_m;
        if (by > worst) worst = by, worst_at = {s, z};
      }
    }
    write_plot_data(dir, "alt" + std::to_string(i) + ".dat", alt.str());
    layers.push_back("'alt" + std::to_string(i) + ".dat' with lines lw " + (i ? "1.5" : "2.5") + " lc rgb '" +
                     colour(i) + "' title " + gnuplot_quote(paths[i].label) + " noenhanced");
    if (!bad.str().empty()) {
      write_plot_data(dir, "bad" + std::to_string(i) + ".dat", bad.str());
      layers.push_back("'bad" + std::to_string(i) + ".dat' with points pt 6 ps 0.9 lc rgb '#d50000' " +
                       (any_bad ? "notitle" : "title 'out of the band'"));
      any_bad = true;
      if (i == 0) {  // the worst place, said where it is (inside the plot, whichever end it is at)
        const bool right_half = worst_at.first > 0.5 * length;
        extra << "set label 10 'worst: " << fixed(worst, "%.2f") << " m out of the band' at " << num(worst_at.first)
              << "," << num(worst_at.second) << (right_half ? " right offset -1,1" : " left offset 1,1")
              << " tc rgb '#d50000' front\n";
      }
    }
  }
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  const double span = std::max(hi - lo, 1.0);
  std::ostringstream s;
  const bool sorties = paths.size() > 1 && paths[1].follows;
  s << (sorties ? "set title 'Altitude along the sorties, one after another, over the terrain under them'\n"
                : "set title 'Altitude along the path, over the terrain under it'\n")
    << "set xlabel 'distance along the path (m)'\nset ylabel '"
    << (m.geo ? "altitude (m AMSL)" : "altitude z (m, ENU frame)") << "'\n"
    << "set yrange [" << num(lo - 0.06 * span) << ":" << num(hi + 0.1 * span) << "]\n"
    << "set grid ytics lc rgb '#dddddd'\nset xtics nomirror\nset key outside below horizontal samplen 2.5\n"
    << "set lmargin 10\nset rmargin 4\n"
    << extra.str() << plot_command(layers);
  return {s.str(), {1000, 520}};
}

// The power and the battery used over the flight every figure is of: as
// ArduCopter flies the file (cost-model.md 4f), holds included, by default;
// else the profile of 4c (at each phase's end) or the paper model's (at each
// waypoint). The plot drew 4c's for every flight: a sortie's ended near 81 s
// and 43 % where its row said 126.3 s and 68.8 % (the holds, the stops).
namespace {

struct DrawnFlight {
  std::vector<std::pair<double, double>> power, battery;  // (t, W), (t, J so far)
};
DrawnFlight drawn_flight(const mission::Mission& m, const cost::EnergyModel& energy, const PlottedPath& p) {
  DrawnFlight d;
  const auto flown = cost::CostModel(m).flown(p.path, p.speeds, p.holds_s);
  if (!flown || flown->power_t.size() < 2) {
    d.power = energy.power_profile(p.path, p.speeds, kMaxPlotPoints);
    d.battery = energy.battery_profile(p.path, p.speeds, kMaxPlotPoints);
    return d;
  }
  const auto& t = flown->power_t;
  const auto& w = flown->power_w;
  const std::size_t stride = std::max<std::size_t>(1, t.size() / kMaxPlotPoints);
  double used = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (i > 0) used += 0.5 * (w[i] + w[i - 1]) * (t[i] - t[i - 1]);
    if (i % stride != 0 && i + 1 != t.size()) continue;
    d.power.emplace_back(t[i], w[i]);
    d.battery.emplace_back(t[i], used);
  }
  return d;
}

}  // namespace

Script power(const std::string& dir, const mission::Mission& m, const std::vector<PlottedPath>& paths) {
  const cost::EnergyModel energy(m.vehicle, m.wind);
  std::vector<double> watts;
  std::vector<std::pair<double, double>> peaks;  // per path: (t, P) of its highest sample
  double battery_top = 0, t_end = 0;
  std::vector<std::string> layers;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const Path& path = paths[i].path;
    if (path.size() < 2) {
      peaks.push_back({0, -1});  // peaks[i] is path i's: none here
      layers.push_back(legend_only(i, paths[i].label));
      continue;
    }
    std::ostringstream power, battery;
    battery << "0 0\n";
    std::pair<double, double> peak{0, -1};
    const auto drawn = drawn_flight(m, energy, paths[i]);
    for (const auto& [t, w] : drawn.power) {
      power << num(t) << " " << num(w) << "\n";
      watts.push_back(w);
      if (w > peak.second) peak = {t, w};
      t_end = std::max(t_end, t);
    }
    peaks.push_back(peak);
    for (const auto& [t, joules] : drawn.battery) {
      const double percent = 100 * joules / energy.e_max_j();
      battery << num(t) << " " << num(percent) << "\n";
      battery_top = std::max(battery_top, percent);
    }
    write_plot_data(dir, "power" + std::to_string(i) + ".dat", power.str().empty() ? "0 NaN\n" : power.str());
    write_plot_data(dir, "battery" + std::to_string(i) + ".dat", battery.str());
    layers.push_back("'power" + std::to_string(i) + ".dat' with lines lw " + (i ? "1.5" : "2") + " lc rgb '" +
                     colour(i) + "' title " + gnuplot_quote(paths[i].label + ": power") + " noenhanced");
    layers.push_back("'battery" + std::to_string(i) + ".dat' axes x1y2 with linespoints dt 2 pt 7 ps 0.5 lc rgb '" +
                     colour(i) + "' title " + gnuplot_quote(paths[i].label + ": battery used") + " noenhanced");
  }
  // The axis starts at 0 and fits what is flown, not one sample: a peak over
  // twice the 99th percentile is written down, not drawn to scale.
  double y_top = 1;
  std::ostringstream extra;
  if (!watts.empty()) {
    std::vector<double> sorted = watts;
    std::sort(sorted.begin(), sorted.end());
    const double typical = sorted[static_cast<std::size_t>(0.99 * static_cast<double>(sorted.size() - 1))];
    const double highest = sorted.back();
    y_top = highest <= 2 * typical ? 1.1 * highest : 1.25 * typical;
    for (std::size_t i = 0; i < peaks.size(); ++i)
      if (peaks[i].second > y_top)
        extra << "set label " << 20 + i << " "
              << gnuplot_quote("peak " + fixed(peaks[i].second, "%.0f") + " W at " + fixed(peaks[i].first, "%.1f") +
                               " s (off the scale)")
              << " at " << num(peaks[i].first) << "," << num(y_top * (0.96 - 0.06 * static_cast<double>(i)))
              << " right offset -1,0 tc rgb '" << colour(i) << "' front noenhanced\n"
              << "set arrow " << 20 + i << " from " << num(peaks[i].first) << "," << num(y_top * 0.9) << " to "
              << num(peaks[i].first) << "," << num(y_top) << " head filled size screen 0.008,25 lc rgb '" << colour(i)
              << "' front\n";
  }
  if (!paths.empty()) {
    std::vector<double> at;
    for (const auto& row : waypoint_table(m, paths.front().path, paths.front().speeds, paths.front().holds_s))
      at.push_back(row.time_s);
    extra << waypoint_axis(std::max(t_end, at.back()), at);
  }
  std::ostringstream s;
  s << "set title 'Power drawn along the path, and the battery used'\nset xlabel 'flight time (s)'\n"
    << "set ylabel 'power (W)'\nset y2label 'battery used (%)'\nset yrange [0:" << num(y_top) << "]\n"
    << "set y2range [0:" << num(std::max(0.1, 1.15 * battery_top)) << "]\nset y2tics\nset ytics nomirror\n"
    << "set xtics nomirror\nset grid ytics lc rgb '#dddddd'\nset key outside below horizontal samplen 2.5\n"
    << "set lmargin 10\nset rmargin 10\n"
    << extra.str() << plot_command(layers);
  return {s.str(), {1000, 480}};
}

}  // namespace uavplan::cli::plot
