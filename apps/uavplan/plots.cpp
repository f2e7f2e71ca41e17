#include "plots.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "uavplan/cost/energy_model.hpp"

extern char** environ;

namespace uavplan::cli {

namespace {

// One colour per planner in every plot: the n-th path always gets the n-th.
constexpr const char* kPathColours[] = {"#1565c0", "#ef6c00", "#6a1b9a", "#c62828", "#00838f", "#558b2f"};

std::string colour(std::size_t i) { return kPathColours[i % std::size(kPathColours)]; }

void write_data(const std::string& dir, const std::string& name, const std::string& content) {
  std::ofstream out(dir + "/plot-data/" + name, std::ios::trunc);
  out << content;
  if (!out) throw std::runtime_error("cannot write plot data " + name);
}

// 'f1' with ... title 'a', 'f2' ... : file names are ours, labels quoted.
std::string series(const std::string& stem, const std::vector<PlottedPath>& paths, const std::string& style) {
  std::ostringstream s;
  for (std::size_t i = 0; i < paths.size(); ++i)
    s << (i ? ", " : "") << "'" << stem << i << ".dat' " << style << " lc rgb '" << colour(i) << "' title "
      << gnuplot_quote(paths[i].label) << " noenhanced";
  return s.str();
}

// Runs gnuplot SCRIPT in `cwd` with stderr to LOG; false on failure or
// after 60 s. No shell: argv is a fixed list.
bool run_gnuplot(const std::string& cwd, const std::string& script, const std::string& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, cwd.c_str());
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::string program = "gnuplot", arg = script;
  char* argv[] = {program.data(), arg.data(), nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return false;
  int status = 0;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > give_up) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

std::string first_line_of(const std::string& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t^") != std::string::npos) last = line;
  return last.empty() ? "gnuplot failed" : gnuplot_quote(last).substr(1, 160);
}

// Evenly spaced points along the polyline, at most `count`, waypoints kept.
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

}  // namespace

std::string gnuplot_quote(const std::string& text) {
  std::string out = "'";
  for (char ch : text.substr(0, 200)) {
    if (ch == '\'')
      out += "''";
    else if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f)
      out += ' ';
    else
      out += ch;
  }
  return out + "'";
}

void render_with_gnuplot(const std::string& dir, const std::string& name, const std::string& script) {
  const std::string work = dir + "/plot-data";
  for (const auto& [terminal, ext] :
       {std::pair{"pngcairo size 1000,700", "png"}, std::pair{"svg size 1000,700", "svg"}}) {
    const std::string gp = name + "." + ext + ".gp";
    write_data(dir, gp,
               std::string("set terminal ") + terminal + "\nset output '../" + name + "." + ext + "'\n" + script);
    if (!run_gnuplot(work, gp, work + "/gnuplot.log")) {
      std::error_code ignored;
      for (const char* e : {"png", "svg"}) std::filesystem::remove(dir + "/" + name + "." + e, ignored);
      throw std::runtime_error(name + ": " + first_line_of(work + "/gnuplot.log"));
    }
  }
}

namespace {

// The trees of the top view: circles (trunk and safety margin) when they
// are large enough to see; on maps where the margin is under two pixels
// across, dots. A circle is a polyline in gnuplot's SVG (some 2.8 kB each):
// 20,000 trees made a 114 MB page and most of a plan's time.
std::string tree_series(const mission::Mission& m) {
  constexpr double kPlotWidthPx = 750;  // of the 1000 px terminal, the key outside
  const double metres_per_px = std::max(m.world.area.width_m, m.world.area.depth_m) / kPlotWidthPx;
  double largest = 0;
  for (const auto& c : m.world.obstacles) largest = std::max(largest, c.radius + m.vehicle.safety_radius_m);
  if (largest >= metres_per_px)
    return "'trees.dat' using 1:2:3 with circles fill solid 0.5 noborder lc rgb '#2e7d32' title 'trees', "
           "'trees.dat' using 1:2:4 with circles lc rgb '#66bb6a' dt 2 title 'safety margin (r + r_{safe})'";
  return "'trees.dat' using 1:2 with points pt 7 ps 0.15 lc rgb '#2e7d32' title 'trees (under a pixel: dots)'";
}

}  // namespace

std::vector<std::string> write_path_plots(const std::string& dir, const mission::Mission& m,
                                          const std::vector<PlottedPath>& paths) {
  std::filesystem::create_directories(dir + "/plot-data");
  const double r_safe = m.vehicle.safety_radius_m;
  std::ostringstream trees, outline, marks;
  for (const auto& c : m.world.obstacles)
    trees << c.center.x() << " " << c.center.y() << " " << c.radius << " " << c.radius + r_safe << "\n";
  const auto polygon = m.world.area.outline();
  for (const Vec2& v : polygon) outline << v.x() << " " << v.y() << "\n";
  outline << polygon.front().x() << " " << polygon.front().y() << "\n";
  marks << m.start.x() << " " << m.start.y() << " start\n" << m.goal.x() << " " << m.goal.y() << " goal\n";
  write_data(dir, "trees.dat", trees.str());
  write_data(dir, "area.dat", outline.str());
  write_data(dir, "marks.dat", marks.str());

  const cost::EnergyModel energy(m.vehicle, m.wind);
  for (std::size_t i = 0; i < paths.size(); ++i) {
    std::ostringstream xy, alt, power, numbers;
    const Path& path = paths[i].path;
    for (std::size_t j = 0; j < path.size(); ++j) {
      xy << path[j].x() << " " << path[j].y() << "\n";
      if (j > 0 && j + 1 < path.size()) numbers << path[j].x() << " " << path[j].y() << " " << j << "\n";
    }
    std::ostringstream tops, bad, battery;
    for (const auto& [s, p] : along(path, kMaxPlotPoints)) {
      const double ground = m.world.terrain.height_at(p.x(), p.y()), h = p.z() - ground;
      alt << s << " " << h << "\n";
      if (!(h >= m.band.min_m && h <= m.band.max_m)) bad << s << " " << h << "\n";  // a violation, marked
      // Tree tops the path passes over or beside (within r + r_safe), in the same frame.
      for (const auto& c : m.world.obstacles)
        if ((p.head<2>() - c.center).norm() < c.radius + r_safe) tops << s << " " << c.top_z() - ground << "\n";
    }
    for (const auto& [t, watts] : energy.power_profile(path, paths[i].speeds, kMaxPlotPoints))
      power << t << " " << watts << "\n";
    for (const auto& [t, joules] : energy.battery_profile(path, paths[i].speeds, kMaxPlotPoints))
      battery << t << " " << 100 * joules / energy.e_max_j() << "\n";
    write_data(dir, "tops" + std::to_string(i) + ".dat", tops.str().empty() ? "0 -1000\n" : tops.str());
    write_data(dir, "bad" + std::to_string(i) + ".dat", bad.str().empty() ? "0 -1000\n" : bad.str());
    write_data(dir, "battery" + std::to_string(i) + ".dat", battery.str().empty() ? "0 0\n" : battery.str());
    write_data(dir, "path" + std::to_string(i) + ".dat", xy.str());
    write_data(dir, "numbers" + std::to_string(i) + ".dat", numbers.str());
    write_data(dir, "alt" + std::to_string(i) + ".dat", alt.str());
    write_data(dir, "power" + std::to_string(i) + ".dat", power.str());
  }

  const auto& area = m.world.area;
  std::ostringstream top;
  top << "set title " << gnuplot_quote("Top view: " + m.name) << " noenhanced\nset size ratio -1\nset xrange ["
      << area.x_min_m << ":" << area.width_m << "]\nset yrange [" << area.y_min_m << ":" << area.depth_m
      << "]\nset xlabel 'east (m)'\nset ylabel 'north (m)'\nset key outside right\nset grid\n"
      << "plot 'area.dat' with lines lw 2 lc rgb '#424242' title 'field', " << tree_series(m);
  if (!paths.empty()) top << ", " << series("path", paths, "with linespoints lw 2 pt 7 ps 0.6");
  if (!paths.empty()) top << ", 'numbers0.dat' using 1:2:3 with labels offset 0.8,0.8 font ',8' notitle";
  top << ", 'marks.dat' using 1:2 with points pt 5 ps 1.5 lc rgb 'black' notitle"
      << ", 'marks.dat' using 1:2:3 with labels offset 0,-1.2 notitle\n";

  std::ostringstream alt;
  alt << "set title 'Height above terrain along the path (terrain at 0)'\nset xlabel 'distance along the path (m)'\n"
      << "set ylabel 'height above terrain (m)'\nset grid\nset key outside right\n"
      << "set yrange [" << std::min(-0.5, m.band.min_m - 1) << ":" << m.band.max_m + 1 << "]\n"
      << "plot 0 with filledcurves y1=" << std::min(-0.5, m.band.min_m - 1) << " lc rgb '#8d6e63' title 'terrain', "
      << m.band.min_m << " with lines dt 2 lc rgb 'red' title 'z_{min}', " << m.band.max_m
      << " with lines dt 2 lc rgb 'red' title 'z_{max}'"
      << (paths.empty() ? "" : ", " + series("alt", paths, "with lines lw 2"));
  for (std::size_t i = 0; i < paths.size(); ++i)
    alt << ", 'tops" << i << ".dat' with points pt 9 ps 0.8 lc rgb '#2e7d32' " << (i ? "notitle" : "title 'tree tops'")
        << ", 'bad" << i << ".dat' with points pt 6 ps 1.2 lc rgb 'red' "
        << (i ? "notitle" : "title 'out of the band'");
  alt << "\n";

  std::ostringstream pw;
  pw << "set title 'Power along the path (P_{hover} + alpha |v|^2 + beta |a|^2)'\nset xlabel 'time (s)'\n"
     << "set ylabel 'power (W)'\nset y2label 'battery used (%)'\nset y2tics\nset ytics nomirror\nset grid\n"
     << "set key outside right\nplot "
     << (paths.empty() ? std::string("0 notitle") : series("power", paths, "with lines lw 2"));
  for (std::size_t i = 0; i < paths.size(); ++i)
    pw << ", 'battery" << i << ".dat' axes x1y2 with linespoints dt 3 pt 7 ps 0.4 lc rgb '" << colour(i) << "' title "
       << gnuplot_quote(paths[i].label + ": battery %") << " noenhanced";
  pw << "\n";

  std::vector<std::string> failed;
  for (const auto& [name, script] :
       {std::pair{"top-view", top.str()}, std::pair{"altitude", alt.str()}, std::pair{"power", pw.str()}}) {
    try {
      render_with_gnuplot(dir, name, script);
    } catch (const std::exception& e) {
      failed.push_back(e.what());
    }
  }
  return failed;
}

}  // namespace uavplan::cli
