#pragma once
// Plots of planned paths, drawn by gnuplot (PNG and SVG of each).
#include <string>
#include <vector>

#include "uavplan/mission/mission.hpp"

namespace uavplan::cli {

struct PlottedPath {
  std::string label;
  Path path;
};

/// Writes DIR/top-view, DIR/altitude and DIR/power, each .png and .svg:
/// the area with the trees and their safety margins and every path; the
/// height above the terrain along each path against the band; the power
/// drawn over time (cost-model.md section 4). Throws std::runtime_error
/// when gnuplot fails.
void write_path_plots(const std::string& dir, const mission::Mission& mission, const std::vector<PlottedPath>& paths);

/// Runs gnuplot on `script` (a set output/terminal is prepended for each of
/// PNG and SVG): DIR/NAME.png and DIR/NAME.svg.
void render_with_gnuplot(const std::string& dir, const std::string& name, const std::string& script);

}  // namespace uavplan::cli
