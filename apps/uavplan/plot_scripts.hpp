#pragma once
// The gnuplot scripts behind write_path_plots, one per plot, and what they
// share. Each writes its data files into DIR/plot-data and returns the
// script with the size it is drawn at.
#include <sstream>
#include <string>
#include <vector>

#include "plots.hpp"

namespace uavplan::cli::plot {

struct Script {
  std::string text;
  PlotSize size;
};

Script top_view(const std::string& dir, const mission::Mission& m, const std::vector<PlottedPath>& paths);
Script altitude(const std::string& dir, const mission::Mission& m, const std::vector<PlottedPath>& paths);
Script power(const std::string& dir, const mission::Mission& m, const std::vector<PlottedPath>& paths);

/// One colour per path in every plot: the n-th path always gets the n-th.
std::string colour(std::size_t i);

/// A round step (1, 2 or 5 times a power of ten) near range / count.
double nice_step(double range, int count);

/// Evenly spaced points along the polyline, at most about `count`, every
/// waypoint kept: (distance from the start, point).
std::vector<std::pair<double, Vec3>> along(const Path& path, std::size_t count);

/// A number for a script: locale-free, enough digits.
std::string num(double v);

/// The top axis of a profile: x and x2 from 0 to `end`, a tick and a faint
/// grid line per waypoint of the plan, labelled S, 1 .. N, G, at
/// `positions` (one per waypoint).
std::string waypoint_axis(double end, const std::vector<double>& positions);

/// A key entry with nothing drawn, in the i-th path's colour: how every plot
/// shows a path of fewer than 2 points (a planner that found none).
std::string legend_only(std::size_t i, const std::string& title);

/// "plot A, B, ..." (a line each); "plot NaN notitle" for no layer.
std::string plot_command(const std::vector<std::string>& layers);

}  // namespace uavplan::cli::plot
