// uavplan: the ground-control-station client.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <new>
#include <string>
#include <vector>

#include "commands.hpp"
#include "dds_node.hpp"
#include "run_identity.hpp"
#include "uavplan/io/edit_distance.hpp"
#include "uavplan/io/printable.hpp"

namespace {

// One line for an exception, and its exit code. In every command a bad DDS
// set-up (profile, domain, security files) is bad input and an error of the
// running system is a system error; anything else is `otherwise`.
int say(const std::exception& e, int otherwise) {
  std::fprintf(stderr, "uavplan: %s\n", uavplan::io::printable(e.what()).c_str());
  if (dynamic_cast<const uavplan::dds::DdsConfigError*>(&e) != nullptr) return uavplan::cli::kBadInput;
  if (dynamic_cast<const uavplan::dds::DdsError*>(&e) != nullptr) return uavplan::cli::kSystemError;
  return otherwise;
}

}  // namespace

int uavplan::cli::exit_code_of(const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::exception& e) {  // a command's own failures are its input's
    return say(e, kBadInput);
  }
}

namespace {

// The command a user meant: the nearest name, if it is near enough to be
// a slip (or the word starts one); empty otherwise.
std::string nearest_command(const std::string& typed, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_distance = SIZE_MAX;
  for (const auto& name : names) {
    const std::size_t d = name.rfind(typed, 0) == 0 ? 1 : uavplan::io::edit_distance(typed, name);
    if (d < best_distance) best_distance = d, best = name;
  }
  return best_distance <= std::max<std::size_t>(2, typed.size() / 3) ? best : std::string();
}

// Every number on the command line as a person means it (issue 28:
// CLI11 reads integers in C's base 0, so `--seed 010` was 8 and `--seed
// 008` out of range; `--deadline nan` passed every range check): integers
// are decimal (leading zeros allowed, no 0x, 0b or 0o), floating-point
// options finite. Applied to every option of every command by its type.
void numbers_as_meant(CLI::App& app) {
  const auto decimal = CLI::Validator(
      [](std::string& value) -> std::string {
        std::size_t i = value.find_first_not_of(" \t");
        if (i == std::string::npos) return "expected a decimal integer, got '" + value + "'";
        std::string sign;
        if (value[i] == '+' || value[i] == '-') sign = value[i] == '-' ? "-" : "", ++i;
        const std::size_t end = value.find_last_not_of(" \t") + 1;
        std::string digits = value.substr(i, end - i);
        if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos)
          return "expected a decimal integer, got '" + value + "'";
        digits.erase(0, std::min(digits.find_first_not_of('0'), digits.size() - 1));
        value = sign + digits;
        return {};
      },
      "", "decimal");
  const auto finite = CLI::Validator(
      [](std::string& value) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(value.c_str(), &end);
        if (value.find_first_of("xXpP") != std::string::npos || !std::isfinite(v))
          return "expected a finite decimal number, got '" + value + "'";
        return {};
      },
      "", "finite");
  for (CLI::Option* option : app.get_options()) {
    const std::string type = option->get_type_name();
    if (type.rfind("INT", 0) == 0 || type.rfind("UINT", 0) == 0)
      option->transform(decimal);
    else if (type.rfind("FLOAT", 0) == 0)
      option->transform(finite);
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) numbers_as_meant(*sub);
}

}  // namespace

// A standard stream the caller closed: its number held by /dev/null, so
// that no file this process opens becomes "stdout" and gets the summary;
// a closed stdout is then said as the write error it is.
bool occupy_closed_streams() {
  bool stdout_closed = false;
  for (int fd = 0; fd <= 2; ++fd)
    if (::fcntl(fd, F_GETFD) < 0 && errno == EBADF) {
      if (fd == 1) stdout_closed = true;
      if (::open("/dev/null", fd == 0 ? O_RDONLY : O_WRONLY) != fd) std::_Exit(uavplan::cli::kSystemError);
    }
  return stdout_closed;
}

// The summary or JSON the command printed must have reached stdout: a full
// disk, a closed pipe or a closed stream is exit 4 with a message (issue 28:
// exit 0 and nothing said).
int with_stdout_checked(int code, bool stdout_closed) {
  errno = 0;
  const bool failed = std::fflush(stdout) != 0 || std::ferror(stdout);
  if (!failed && !stdout_closed) return code;
  const int error = stdout_closed ? EBADF : errno;
  std::fprintf(stderr, "uavplan: cannot write to standard output (%s): the output is lost\n",
               error ? std::strerror(error) : "write error");
  return uavplan::cli::kSystemError;
}

namespace {
int run(int argc, char** argv) {
  using namespace uavplan::cli;
  const bool stdout_closed = occupy_closed_streams();
  std::signal(SIGPIPE, SIG_IGN);  // a closed pipe is a write error said below, not a silent death
  remember_command_line(argc, argv);
  CLI::App app{"uavplan: energy-aware quadcopter path planning (GEPSO)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("uavplan ") + UAVPLAN_VERSION);
  std::map<std::string, Action> actions;
  actions["plan"] = add_plan_command(app);
  actions["evaluate"] = add_evaluate_command(app);
  actions["world"] = add_world_command(app);
  actions["status"] = add_status_command(app);
  actions["set-default-planner"] = add_set_default_planner_command(app);
  actions["set-world"] = add_set_world_command(app);
  actions["launch"] = add_launch_command(app);
  actions["bench"] = add_bench_command(app);
  actions["bench-energy"] = add_energy_bench_command(app);
  actions["optimum"] = add_optimum_command(app);
  numbers_as_meant(app);

  // A first word that is no command: name it, and the one meant.
  if (argc >= 2 && argv[1][0] != '-' && !actions.count(argv[1])) {
    std::vector<std::string> names;
    for (const auto& [name, action] : actions) names.push_back(name);
    const std::string meant = nearest_command(argv[1], names);
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    std::string typed(argv[1]);
    for (char& ch : typed)
      if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ch = '?';  // no terminal control from argv
    if (!meant.empty())
      std::fprintf(stderr, "uavplan: '%s' is not a command; did you mean '%s'? (uavplan --help lists them)\n",
                   typed.c_str(), meant.c_str());
    else
      std::fprintf(stderr, "uavplan: '%s' is not a command; expected one of: %s\n", typed.c_str(), list.c_str());
    return kBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version: what was asked for, exit 0
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kBadInput;  // bad input is exit code 2, whatever CLI11 would return
  }
  // Nothing escapes as an abort: an exception a command did not expect is one
  // line and exit code 4.
  try {
    for (const auto* sub : app.get_subcommands())
      return with_stdout_checked(actions.at(sub->get_name())(), stdout_closed);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "uavplan: out of memory\n");
    return kSystemError;
  } catch (const std::exception& e) {
    return say(e, kSystemError);
  }
  return kBadInput;
}
}  // namespace

// exit_process: a command that planned through the pool leaves DDS without a
// goodbye (services/common/dds_node.hpp says why).
int main(int argc, char** argv) { uavplan::dds::exit_process(run(argc, argv)); }
