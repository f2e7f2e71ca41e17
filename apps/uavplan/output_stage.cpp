#include "output_stage.hpp"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace uavplan::cli {

namespace fs = std::filesystem;

namespace {

constexpr const char* kStagePrefix = ".uavplan-stage-";

// Stages of runs killed before they could remove their own: a day is longer
// than any run (the deadline limit), so an older one is nobody's.
void remove_abandoned_stages(const std::string& out) {
  std::error_code ec;
  const auto too_old = fs::file_time_type::clock::now() - std::chrono::hours(25);
  for (const auto& entry : fs::directory_iterator(out, ec)) {
    std::error_code ignored;
    if (entry.path().filename().string().rfind(kStagePrefix, 0) == 0 && entry.is_directory(ignored) &&
        entry.last_write_time(ignored) < too_old)
      fs::remove_all(entry.path(), ignored);
  }
}

}  // namespace

OutputStage::OutputStage(std::string out_dir) : out_(std::move(out_dir)) {
  std::error_code ec;
  fs::create_directories(out_, ec);
  if (ec || !fs::is_directory(out_)) throw std::runtime_error("--out " + out_ + ": cannot create the folder");
  remove_abandoned_stages(out_);
  // A name no other run can have, even one with the same pid in another
  // container or on another host writing to the same folder.
  std::string pattern = out_ + "/" + kStagePrefix + "XXXXXX";
  if (::mkdtemp(pattern.data()) == nullptr)
    throw std::runtime_error("--out " + out_ + ": cannot write there (" + std::strerror(errno) + ")");
  stage_ = pattern;
}

OutputStage::~OutputStage() {
  std::error_code ignored;
  fs::remove_all(stage_, ignored);
}

void OutputStage::write(const std::string& name, const std::string& text) {
  std::ofstream out(stage_ + "/" + name, std::ios::binary | std::ios::trunc);
  out << text;
  out.flush();
  if (!out) throw std::runtime_error("--out " + out_ + ": cannot write " + name + " (disk full?)");
}

std::set<std::string> OutputStage::names() const {
  std::set<std::string> staged;
  for (const auto& entry : fs::directory_iterator(stage_))
    if (entry.is_regular_file()) staged.insert(entry.path().filename().string());
  return staged;
}

namespace {
constexpr const char* kManifest = ".uavplan-outputs";

// The names the last commit into `out` wrote (empty if it left no list, or
// the list is not a regular file of sane size).
std::set<std::string> last_written(const std::string& out) {
  const std::string path = out + "/" + kManifest;
  std::error_code ec;
  if (fs::symlink_status(path, ec).type() != fs::file_type::regular || fs::file_size(path, ec) > 65536) return {};
  std::ifstream in(path);
  std::set<std::string> names;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line.find('/') == std::string::npos) names.insert(line);
  return names;
}
}  // namespace

std::set<std::string> OutputStage::commit(const std::set<std::string>& owned) {
  std::set<std::string> staged = names();
  staged.erase(kManifest);
  // Every target must be replaceable before anything moves.
  for (const auto& name : staged)
    if (fs::is_directory(fs::symlink_status(out_ + "/" + name)))
      throw std::runtime_error("--out " + out_ + ": " + name + " is a folder; nothing was replaced");
  const std::set<std::string> before = last_written(out_);
  std::string manifest;
  for (const auto& name : staged) manifest += name + "\n";
  write(kManifest, manifest);
  std::error_code ec;
  for (const auto& name : staged) {
    fs::rename(stage_ + "/" + name, out_ + "/" + name, ec);
    if (ec) throw std::runtime_error("--out " + out_ + ": cannot replace " + name + " (" + ec.message() + ")");
  }
  for (const auto& name : owned) {  // a stale output of the last plan, and only that
    const std::string path = out_ + "/" + name;
    if (!staged.count(name) && before.count(name) && fs::symlink_status(path, ec).type() == fs::file_type::regular)
      fs::remove(path, ec);
  }
  fs::rename(stage_ + "/" + kManifest, out_ + "/" + kManifest, ec);
  return staged;
}

}  // namespace uavplan::cli
