#pragma once
// Plots of planned paths, drawn by gnuplot (PNG and SVG of each).
//
// Data never becomes code: gnuplot runs without a shell (posix_spawn, its
// arguments a fixed list), in DIR/plot-data, on scripts that name only files
// of fixed names there; every text that comes from a mission (its name, a
// label) is passed through gnuplot_quote and printed "noenhanced".
#include <string>
#include <vector>

#include "uavplan/mission/mission.hpp"

namespace uavplan::cli {

struct PlottedPath {
  std::string label;
  Path path;
  std::vector<double> speeds;  ///< per segment; empty: the cruise speed
};

/// Points per plotted curve at most: long flights are decimated, so a plot's
/// memory and time are bounded whatever the mission's dt or speed.
inline constexpr std::size_t kMaxPlotPoints = 2000;

/// Writes DIR/top-view, DIR/altitude and DIR/power, each .png and .svg:
/// the area with the trees and their safety margins and every path; the
/// height above the terrain along each path against the band; the power
/// drawn over time (cost-model.md section 4). Returns the names of the plots
/// that failed, each with gnuplot's reason (a failed plot leaves no file).
std::vector<std::string> write_path_plots(const std::string& dir, const mission::Mission& mission,
                                          const std::vector<PlottedPath>& paths);

/// Runs gnuplot on `script` in DIR/plot-data (a terminal and an output of
/// ../NAME.png and ../NAME.svg are prepended). Throws std::runtime_error
/// with gnuplot's first error line when it fails; then neither file is left.
void render_with_gnuplot(const std::string& dir, const std::string& name, const std::string& script);

/// `text` as a gnuplot single-quoted string literal: quotes doubled, control
/// characters (which would end the command) replaced, cut to 200 bytes.
std::string gnuplot_quote(const std::string& text);

}  // namespace uavplan::cli
