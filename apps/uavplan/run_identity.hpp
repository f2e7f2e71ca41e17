#pragma once
// What identifies one run of `uavplan plan`, for the report a person signs
// off and for --json: the program, when, the mission file and its hash, the
// command line, and where the plan was computed.
#include <string>

namespace uavplan::cli {

struct RunIdentity {
  std::string version;         ///< "uavplan 0.1.0"
  std::string generated_utc;   ///< ISO 8601, e.g. 2025-05-01T09:30:12Z
  std::string mission_file;    ///< as given on the command line
  std::string mission_sha256;  ///< of the bytes that were loaded
  std::string command_line;    ///< as typed, quoted for reading (never run)
  std::string planned_by;      ///< "this process", or the pool member, island and world version
};

/// Keeps argv for command_line(); main calls it once.
void remember_command_line(int argc, const char* const* argv);

/// A RunIdentity with the version, the time now and the command line
/// filled in; the mission file and its hash from `mission_text`.
RunIdentity identify_run(const std::string& mission_file, const std::string& mission_text);

/// Lower-case hex SHA-256 of `bytes`.
std::string sha256_hex(const std::string& bytes);

}  // namespace uavplan::cli
