#include "plots.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "uavplan/cost/energy_model.hpp"

namespace uavplan::cli {

namespace {

std::string data_file(const std::string& dir, const std::string& name, const std::string& content) {
  const std::string path = dir + "/plot-data/" + name;
  std::ofstream(path) << content;
  return path;
}

// "f1" title 'a', "f2" title 'b', ... with one style for all.
std::string series(const std::vector<std::string>& files, const std::vector<PlottedPath>& paths,
                   const std::string& style) {
  std::ostringstream s;
  for (std::size_t i = 0; i < files.size(); ++i)
    s << (i ? ", " : "") << "'" << files[i] << "' " << style << " title '" << paths[i].label << "'";
  return s.str();
}

}  // namespace

void render_with_gnuplot(const std::string& dir, const std::string& name, const std::string& script) {
  for (const auto& [terminal, ext] :
       {std::pair{"pngcairo size 1000,700", "png"}, std::pair{"svg size 1000,700", "svg"}}) {
    const std::string gp = dir + "/plot-data/" + name + ".gp";
    std::ofstream(gp) << "set terminal " << terminal << "\nset output '" << dir << "/" << name << "." << ext << "'\n"
                      << script;
    if (std::system(("gnuplot '" + gp + "' 2>'" + dir + "/plot-data/gnuplot.log'").c_str()) != 0)
      throw std::runtime_error("gnuplot failed on " + name + "; see " + dir + "/plot-data/gnuplot.log");
  }
}

void write_path_plots(const std::string& dir, const mission::Mission& m, const std::vector<PlottedPath>& paths) {
  std::filesystem::create_directories(dir + "/plot-data");
  const double r_safe = m.vehicle.safety_radius_m;
  std::ostringstream trees;
  for (const auto& c : m.world.obstacles)
    trees << c.center.x() << " " << c.center.y() << " " << c.radius << " " << c.radius + r_safe << "\n";
  const std::string tree_file = data_file(dir, "trees.dat", trees.str());

  std::vector<std::string> xy, altitude, power;
  const cost::EnergyModel energy(m.vehicle.energy, m.vehicle.cruise_speed_mps);
  for (std::size_t i = 0; i < paths.size(); ++i) {
    std::ostringstream a, b, c;
    double s = 0;
    for (std::size_t j = 0; j < paths[i].path.size(); ++j) {
      const Vec3& p = paths[i].path[j];
      if (j > 0) s += (p - paths[i].path[j - 1]).norm();
      a << p.x() << " " << p.y() << "\n";
      b << s << " " << p.z() - m.world.terrain.height_at(p.x(), p.y()) << "\n";
    }
    for (const auto& [t, watts] : energy.power_profile(paths[i].path)) c << t << " " << watts << "\n";
    xy.push_back(data_file(dir, "path" + std::to_string(i) + ".xy", a.str()));
    altitude.push_back(data_file(dir, "path" + std::to_string(i) + ".alt", b.str()));
    power.push_back(data_file(dir, "path" + std::to_string(i) + ".power", c.str()));
  }

  std::ostringstream top;
  top << "set title 'Top view: " << m.name << "'\nset size ratio -1\nset xrange [0:" << m.world.area.width_m
      << "]\nset yrange [0:" << m.world.area.depth_m << "]\nset xlabel 'east (m)'\nset ylabel 'north (m)'\n"
      << "set key outside right\nset grid\nplot '" << tree_file
      << "' using 1:2:3 with circles fill solid 0.5 noborder lc rgb '#2e7d32' title 'trees', '" << tree_file
      << "' using 1:2:4 with circles lc rgb '#66bb6a' dt 2 title 'safety margin (r + r_{safe})', "
      << series(xy, paths, "with linespoints lw 2 pt 7 ps 0.6") << "\n";
  render_with_gnuplot(dir, "top-view", top.str());

  std::ostringstream alt;
  alt << "set title 'Height above terrain along the path'\nset xlabel 'distance along the path (m)'\n"
      << "set ylabel 'height above terrain (m)'\nset grid\nset key outside right\n"
      << "set yrange [" << std::min(0.0, m.band.min_m - 1) << ":" << m.band.max_m + 1 << "]\n"
      << "plot " << m.band.min_m << " with lines dt 2 lc rgb 'red' title 'z_{min}', " << m.band.max_m
      << " with lines dt 2 lc rgb 'red' title 'z_{max}', "
      << series(altitude, paths, "with linespoints lw 2 pt 7 ps 0.6") << "\n";
  render_with_gnuplot(dir, "altitude", alt.str());

  std::ostringstream pw;
  pw << "set title 'Power along the path (P_{hover} + alpha |v|^2 + beta |a|^2)'\nset xlabel 'time (s)'\n"
     << "set ylabel 'power (W)'\nset grid\nset key outside right\nplot " << series(power, paths, "with lines lw 2")
     << "\n";
  render_with_gnuplot(dir, "power", pw.str());
}

}  // namespace uavplan::cli
