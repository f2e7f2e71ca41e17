#pragma once
// Atomic output for one command: every file is first written to a staging
// folder inside the out folder; only when all of them exist are the files
// this command owns removed from the out folder and the new ones renamed into
// place. A failure before that leaves the previous outputs whole; no file is
// ever half-written or left empty.
#include <set>
#include <string>

namespace uavplan::cli {

class OutputStage {
 public:
  /// Creates OUT (if needed) and a stage of a unique name in it (OUT/.uavplan-stage-XXXXXX; stages left by killed
  /// runs are removed after a day). Throws
  /// std::runtime_error naming OUT when it cannot.
  explicit OutputStage(std::string out_dir);
  ~OutputStage();
  OutputStage(const OutputStage&) = delete;
  OutputStage& operator=(const OutputStage&) = delete;

  /// The staging folder (files written there are committed too).
  [[nodiscard]] const std::string& dir() const { return stage_; }
  void write(const std::string& name, const std::string& text);
  /// The files staged so far, by name.
  [[nodiscard]] std::set<std::string> names() const;

  /// Moves the staged files into OUT (a rename: a symlink there is replaced,
  /// never written through), then removes every name in `owned` that was
  /// not staged now but was written by the last commit into OUT (its list,
  /// OUT/.uavplan-outputs) and is still a regular file: a stale output of an
  /// earlier plan goes, a file or folder of the user's never does. Returns
  /// the names moved.
  std::set<std::string> commit(const std::set<std::string>& owned);

 private:
  std::string out_;
  std::string stage_;
};

}  // namespace uavplan::cli
