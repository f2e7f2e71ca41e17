#pragma once
// Running gnuplot on a script of our own, safely.
//
// Data never becomes code: gnuplot runs without a shell (posix_spawn, its
// arguments a fixed list), in DIR/plot-data, on scripts that name only files
// of fixed names there; every text that comes from a mission (its name, a
// label) is passed through gnuplot_quote and printed "noenhanced".
#include <string>

namespace uavplan::cli {

/// The size of a rendered plot, in pixels (PNG) and points (SVG).
struct PlotSize {
  int width = 1000;
  int height = 700;
};

/// Runs gnuplot on `script` in DIR/plot-data (a terminal and an output of
/// ../NAME.png and ../NAME.svg are prepended). Works whatever DIR is
/// (relative or absolute) and whatever the working directory. Throws
/// std::runtime_error with why when it fails (gnuplot's error line, or why
/// it could not run); then neither file is left.
void render_with_gnuplot(const std::string& dir, const std::string& name, const std::string& script,
                         PlotSize size = {});

/// `text` as a gnuplot single-quoted string literal: quotes doubled, control
/// characters (which would end the command) replaced, cut to 200 bytes.
std::string gnuplot_quote(const std::string& text);
/// `text` as one quoted column of a data file (a label's text): printable,
/// its quotes and backslashes dropped, at most `max_bytes` of it.
std::string data_text(const std::string& text, std::size_t max_bytes = 24);

/// Writes DIR/plot-data/NAME; throws std::runtime_error when it cannot.
void write_plot_data(const std::string& dir, const std::string& name, const std::string& content);

}  // namespace uavplan::cli
