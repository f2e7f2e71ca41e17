#pragma once
// What identifies one run of `uavplan plan`, for the report a person signs
// off and for --json: the program, when, the mission file and its hash, the
// command line, and where the plan was computed.
#include <string>
#include <utility>
#include <vector>

namespace uavplan::cli {

struct RunIdentity {
  std::string version;         ///< "uavplan 0.1.0"
  std::string generated_utc;   ///< ISO 8601, e.g. 2025-05-01T09:30:12Z
  std::string mission_file;    ///< as given on the command line
  std::string mission_sha256;  ///< of the bytes that were loaded
  std::string command_line;    ///< as typed, quoted for reading (never run)
  std::string planned_by;      ///< "this process", or the pool member, island and world version
  /// Each file the mission read beside it (trees, DEM, zones): as the
  /// mission names it, and its SHA-256 when the plan was made. A signed-off
  /// report names the tree list it was planned around, not the YAML alone.
  std::vector<std::pair<std::string, std::string>> inputs_sha256;
};

/// Keeps argv for command_line(); main calls it once.
void remember_command_line(int argc, const char* const* argv);

/// A RunIdentity with the version, the time now and the command line
/// filled in; the mission file and its hash from `mission_text`.
RunIdentity identify_run(const std::string& mission_file, const std::string& mission_text);

/// Lower-case hex SHA-256 of `bytes`.
std::string sha256_hex(const std::string& bytes);

/// id.inputs_sha256 for `files` (each read whole; one that cannot be read
/// says so in place of its hash).
void identify_inputs(RunIdentity& id, const std::vector<std::string>& files);

}  // namespace uavplan::cli
