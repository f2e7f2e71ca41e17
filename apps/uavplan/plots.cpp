#include "plots.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <stdexcept>

#include "plot_scripts.hpp"

namespace uavplan::cli {

namespace plot {

namespace {
constexpr const char* kPathColours[] = {"#1565c0", "#ef6c00", "#6a1b9a", "#c62828", "#00838f", "#558b2f"};
}  // namespace

std::string colour(std::size_t i) { return kPathColours[i % std::size(kPathColours)]; }

double nice_step(double range, int count) {
  if (!(range > 0)) return 1;
  const double raw = range / count;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (raw <= m * magnitude * 1.0001) return m * magnitude;
  return 10 * magnitude;
}

std::vector<std::pair<double, Vec3>> along(const Path& path, std::size_t count) {
  std::vector<std::pair<double, Vec3>> out;
  double total = 0;
  for (std::size_t j = 0; j + 1 < path.size(); ++j) total += (path[j + 1] - path[j]).norm();
  const double step = total > 0 ? total / static_cast<double>(count) : 1;
  double s = 0;
  for (std::size_t j = 0; j + 1 < path.size(); ++j) {
    const double len = (path[j + 1] - path[j]).norm();
    const auto pieces = static_cast<std::size_t>(std::max(1.0, std::ceil(len / step)));
    for (std::size_t i = 0; i < pieces; ++i) {
      const double t = static_cast<double>(i) / static_cast<double>(pieces);
      out.emplace_back(s + t * len, path[j] + t * (path[j + 1] - path[j]));
    }
    s += len;
  }
  if (!path.empty()) out.emplace_back(s, path.back());
  return out;
}

std::string num(double v) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << std::setprecision(10) << (std::isfinite(v) ? v : 0.0);
  return s.str();
}

std::string waypoint_axis(double end, const std::vector<double>& positions) {
  std::string tics = "(";
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const std::string label = i == 0 ? "S" : i + 1 == positions.size() ? "G" : std::to_string(i);
    tics += (i ? ", '" : "'") + label + "' " + num(positions[i]);
  }
  return "set xrange [0:" + num(end) + "]\nset x2range [0:" + num(end) + "]\nset x2tics out nomirror " + tics +
         ")\nset grid x2tics lc rgb '#cccccc' dt 3\nset x2label 'waypoints' offset 0,-0.6\n";
}

std::string legend_only(std::size_t i, const std::string& title) {
  return "NaN with lines lw 1.5 lc rgb '" + colour(i) + "' title " + gnuplot_quote(title) + " noenhanced";
}

std::string plot_command(const std::vector<std::string>& layers) {
  if (layers.empty()) return "plot NaN notitle\n";
  std::string out = "plot ";
  for (std::size_t i = 0; i < layers.size(); ++i) out += (i ? ", \\\n  " : "") + layers[i];
  return out + "\n";
}

}  // namespace plot

std::vector<PlotFailure> write_path_plots(const std::string& dir, const mission::Mission& m,
                                          const std::vector<PlottedPath>& paths) {
  std::vector<PlotFailure> failed;
  std::error_code ec;
  std::filesystem::create_directories(dir + "/plot-data", ec);
  if (ec) {
    for (const char* name : kPathPlotNames) failed.push_back({name, "cannot make " + dir + "/plot-data"});
    return failed;
  }
  using Maker = plot::Script (*)(const std::string&, const mission::Mission&, const std::vector<PlottedPath>&);
  for (const auto& [name, make] : {std::pair<const char*, Maker>{"top-view", plot::top_view},
                                   std::pair<const char*, Maker>{"altitude", plot::altitude},
                                   std::pair<const char*, Maker>{"power", plot::power}}) {
    try {
      const plot::Script script = make(dir, m, paths);
      render_with_gnuplot(dir, name, script.text, script.size);
    } catch (const std::exception& e) {
      std::string reason = e.what();
      if (reason.rfind(std::string(name) + ": ", 0) == 0) reason = reason.substr(std::string(name).size() + 2);
      failed.push_back({name, reason});
    }
  }
  return failed;
}

}  // namespace uavplan::cli
