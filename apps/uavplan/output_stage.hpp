#pragma once
// Atomic output for one command: every file is first written to a staging
// folder inside the out folder; only when all of them exist are the files
// this command owns removed from the out folder and the new ones renamed into
// place. A failure before that leaves the previous outputs whole; no file is
// ever half-written or left empty. Commits into one folder take its lock
// (OUT/.uavplan-lock, removed by the run that made it), so that two runs
// never leave a mixed set (issue 28);
// a target that is an input of the run, or a file uavplan did not write,
// is never replaced.
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace uavplan::cli {

/// A commit refused for what OUT holds (a folder, an input of the run, a
/// file uavplan did not write or the user changed): OUT was not touched,
/// and a run ending on it leaves OUT as it was (no retiring).
struct OutFolderRefused : std::runtime_error {
  using std::runtime_error::runtime_error;
};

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

  /// Files the commit must never replace (the run's inputs: the mission,
  /// its geodata and terrain files).
  void protect(const std::vector<std::string>& inputs) { inputs_ = inputs; }

 private:
  std::string out_;
  std::string stage_;
  std::vector<std::string> inputs_;
};

/// Why writing `names` into OUT would replace one of `inputs` (the same
/// file, by device and inode), or empty.
std::string input_among_outputs(const std::string& out, const std::set<std::string>& names,
                                const std::vector<std::string>& inputs);

/// After a run that wrote nothing: the set the last commit left in OUT (its
/// list, OUT/.uavplan-outputs) moved into OUT/.uavplan-retired, replacing the
/// one retired before, so that OUT holds no vehicle file or result of an
/// earlier run beside this run's failure. Only files that list names and
/// that are still regular files move; nothing else is touched. Returns the
/// names moved (none when OUT does not exist or has no list).
std::set<std::string> retire_outputs(const std::string& out);

}  // namespace uavplan::cli
