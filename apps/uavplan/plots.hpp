#pragma once
// Plots of planned paths, drawn by gnuplot (PNG and SVG of each): a top
// view (the field, its trees and every path, with a scale bar, a north
// arrow, numbered waypoints and, on geodetic missions, lat/lon ticks), the
// altitude along the path over the terrain profile with the band and the
// trees beside it, and the power drawn with the battery used.
#include <string>
#include <vector>

#include "gnuplot.hpp"
#include "uavplan/mission/mission.hpp"

namespace uavplan::cli {

struct PlottedPath {
  std::string label;
  Path path;                    ///< fewer than 2 points: a key entry alone (a planner that found no path)
  std::vector<double> speeds;   ///< per segment; empty: the cruise speed
  std::vector<double> holds_s;  ///< per point: seconds hovered there (a sortie's visit points); empty: none
  /// A sortie flown after the paths before it (not an alternative to them):
  /// the altitude plot draws it after them, over its own terrain.
  bool follows = false;
};

/// A plot that could not be drawn, and why.
struct PlotFailure {
  std::string plot;  ///< top-view, altitude or power
  std::string reason;
};

/// Points per plotted curve at most: long flights are decimated, so a plot's
/// memory and time are bounded whatever the mission's dt or speed.
inline constexpr std::size_t kMaxPlotPoints = 2000;

/// The names of the plots write_path_plots draws, in the order a report shows them.
inline constexpr const char* kPathPlotNames[] = {"top-view", "altitude", "power"};

/// Writes DIR/top-view, DIR/altitude and DIR/power, each .png and .svg.
/// The first path is the plan (numbered in the top view, its terrain profile
/// in the altitude plot); one colour per path in every plot. Returns the
/// plots that failed, each with its reason (a failed plot leaves no file).
std::vector<PlotFailure> write_path_plots(const std::string& dir, const mission::Mission& mission,
                                          const std::vector<PlottedPath>& paths);

}  // namespace uavplan::cli
