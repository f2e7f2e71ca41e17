#include "gnuplot.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>

#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <thread>
#include "uavplan/io/printable.hpp"

namespace uavplan::cli {

namespace {

constexpr auto kGnuplotTimeout = std::chrono::seconds(60);

// The last line of gnuplot's log that says something (its error), printable.
std::string last_line_of(const std::string& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t^") != std::string::npos) last = line;
  if (last.empty()) return "gnuplot failed and said nothing";
  return "gnuplot: " + gnuplot_quote(last).substr(1, 160);
}

// Runs gnuplot SCRIPT (a file name in `cwd`) with stderr to LOG. Returns
// why it failed, or nothing. No shell: argv is a fixed list.
//
// The child opens its files before it changes into `cwd`: the file actions
// run in order, so every path here is the caller's, relative or absolute
// (opening the log after the chdir looked for it relative to the staging
// folder, and every plot of a relative --out failed).
std::optional<std::string> run_gnuplot(const std::string& cwd, const std::string& script, const std::string& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addchdir_np(&actions, cwd.c_str());
  // No start-up file and none of the user's settings (issue 28: a
  // ~/.gnuplot with `set datafile separator ","` removed every tree from the
  // top view): --default-settings reads no gnuplotrc or ~/.gnuplot, and the
  // environment is a fixed one, so that GNUPLOT_LIB, GNUTERM, GDFONTPATH,
  // GNUPLOT_DRIVER_DIR and HOME's files play no part.
  std::string program = "gnuplot", defaults = "--default-settings", arg = script;
  char* argv[] = {program.data(), defaults.data(), arg.data(), nullptr};
  std::string path = "PATH=/usr/local/bin:/usr/bin:/bin", lang = "LC_ALL=C.UTF-8", home = "HOME=" + cwd;
  char* envp[] = {path.data(), lang.data(), home.data(), nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, envp);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return std::string("cannot run gnuplot (") + std::strerror(spawned) + "; is it installed?)";
  int status = 0;
  const auto give_up = std::chrono::steady_clock::now() + kGnuplotTimeout;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > give_up) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return "gnuplot took more than 60 s and was stopped";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return std::nullopt;
  if (WIFSIGNALED(status)) return "gnuplot was killed by signal " + std::to_string(WTERMSIG(status));
  return last_line_of(log);
}

}  // namespace

std::string data_text(const std::string& text, std::size_t max_bytes) {
  std::string out = "\"";
  for (const char ch : io::printable(text.substr(0, max_bytes)))
    if (ch != '"' && ch != '\\') out += ch;
  return out + "\"";
}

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

void write_plot_data(const std::string& dir, const std::string& name, const std::string& content) {
  std::ofstream out(dir + "/plot-data/" + name, std::ios::trunc);
  out << content;
  if (!out) throw std::runtime_error("cannot write plot data " + name);
}

void render_with_gnuplot(const std::string& dir, const std::string& name, const std::string& script, PlotSize size) {
  const std::string work = dir + "/plot-data";
  const std::string dims = std::to_string(size.width) + "," + std::to_string(size.height);
  for (const auto& [terminal, ext] : {std::pair{"pngcairo enhanced font 'Sans,11' size " + dims, "png"},
                                      std::pair{"svg enhanced font 'Sans,11' size " + dims, "svg"}}) {
    const std::string gp = name + "." + ext + ".gp";
    write_plot_data(
        dir, gp,
        "set terminal " + terminal + "\nset encoding utf8\nset output '../" + name + "." + ext + "'\n" + script);
    if (const auto why = run_gnuplot(work, gp, work + "/gnuplot.log")) {
      std::error_code ignored;
      for (const char* e : {"png", "svg"}) std::filesystem::remove(dir + "/" + name + "." + e, ignored);
      throw std::runtime_error(name + ": " + *why);
    }
  }
}

}  // namespace uavplan::cli
