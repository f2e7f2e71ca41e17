#include "output_stage.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include <filesystem>
#include <fstream>
#include <map>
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
  // A file there is the user's: never replaced by a folder, nor written into.
  if (fs::exists(out_, ec) && !fs::is_directory(out_, ec))
    throw std::runtime_error(
        "--out " + out_ + ": is a file, not a folder (uavplan writes a folder of files there); choose another --out");
  fs::create_directories(out_, ec);
  if (ec || !fs::is_directory(out_))
    throw std::runtime_error("--out " + out_ + ": cannot create the folder" + (ec ? " (" + ec.message() + ")" : ""));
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
constexpr const char* kLock = ".uavplan-lock";
constexpr const char* kRetired = ".uavplan-retired";

// OUT's lock, held while a set of outputs moves in or out: flock on a file
// of its own, which the run that created it removes while it holds it (a
// file the user owns is never removed, nor one an older run left). A run
// that waited on a file so removed locks the one at the path instead, so
// that two runs never hold two locks of one folder.
class FolderLock {
 public:
  explicit FolderLock(const std::string& out) : path_(out + "/" + kLock) {
    for (;;) {
      created_ = true;
      fd_ = ::open(path_.c_str(), O_RDONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0644);
      if (fd_ < 0 && errno == EEXIST) {
        created_ = false;
        fd_ = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
        if (fd_ < 0 && errno == ENOENT) continue;  // removed just now by the run that made it
      }
      if (fd_ < 0)
        throw std::runtime_error("--out " + out + ": cannot create its lock " + kLock + " (" + std::strerror(errno) +
                                 ")");
      while (::flock(fd_, LOCK_EX) != 0)
        if (errno != EINTR) {
          ::close(fd_);
          throw std::runtime_error("--out " + out + ": cannot lock it (" + std::strerror(errno) + ")");
        }
      struct stat held {
      }, at_path{};
      if (::fstat(fd_, &held) == 0 && ::lstat(path_.c_str(), &at_path) == 0 && held.st_dev == at_path.st_dev &&
          held.st_ino == at_path.st_ino)
        return;
      ::close(fd_);  // its maker removed it while this run waited: lock the folder's current one
    }
  }
  ~FolderLock() {
    if (created_) ::unlink(path_.c_str());  // while still held: a waiting run then locks afresh
    ::close(fd_);
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
  bool created_ = false;
};

// A file's content as the list records it: its size and FNV-1a hash, in
// hex ("" when it cannot be read). A file uavplan wrote that the user has
// changed since (Mission Planner saved over mission.waypoints) is the
// user's: never replaced, removed or retired.
std::string fingerprint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::uint64_t hash = 14695981039346656037ull;
  std::uintmax_t size = 0;
  char buffer[65536];
  while (in) {
    in.read(buffer, sizeof buffer);
    for (std::streamsize i = 0; i < in.gcount(); ++i)
      hash = (hash ^ static_cast<unsigned char>(buffer[i])) * 1099511628211ull;
    size += static_cast<std::uintmax_t>(in.gcount());
  }
  char text[48];
  std::snprintf(text, sizeof text, "%ju:%016llx", size, static_cast<unsigned long long>(hash));
  return text;
}

// What the last commit into `out` wrote: name and fingerprint, a line each
// (a list of an older uavplan has names alone: those are taken as written).
// Empty if it left no list, or the list is not a regular file of sane size.
std::map<std::string, std::string> last_written(const std::string& out) {
  const std::string path = out + "/" + kManifest;
  std::error_code ec;
  if (fs::symlink_status(path, ec).type() != fs::file_type::regular || fs::file_size(path, ec) > 65536) return {};
  std::ifstream in(path);
  std::map<std::string, std::string> written;
  for (std::string line; std::getline(in, line);) {
    const auto tab = line.find('\t');
    const std::string name = line.substr(0, tab);
    if (!name.empty() && name.find('/') == std::string::npos)
      written[name] = tab == std::string::npos ? "" : line.substr(tab + 1);
  }
  return written;
}

// Whether OUT/name is still what the last commit wrote there.
bool still_as_written(const std::string& out, const std::map<std::string, std::string>& written,
                      const std::string& name) {
  const auto it = written.find(name);
  if (it == written.end()) return false;
  return it->second.empty() || fingerprint(out + "/" + name) == it->second;
}
}  // namespace

std::set<std::string> OutputStage::commit(const std::set<std::string>& owned) {
  std::set<std::string> staged = names();
  staged.erase(kManifest);
  const FolderLock lock(out_);
  const std::map<std::string, std::string> before = last_written(out_);
  // Every target must be replaceable before anything moves: no folder, no
  // input of this run, no file of the user's (one no commit of uavplan's wrote).
  if (const std::string why = input_among_outputs(out_, staged, inputs_); !why.empty())
    throw OutFolderRefused(why + "; nothing was replaced");
  for (const auto& name : staged) {
    const auto status = fs::symlink_status(out_ + "/" + name);
    if (fs::is_directory(status))
      throw OutFolderRefused("--out " + out_ + ": " + name + " is a folder; nothing was replaced");
    // (A symlink there is replaced, never written through, as ever.)
    if (status.type() == fs::file_type::regular && !before.count(name))
      throw OutFolderRefused("--out " + out_ + ": " + name +
                             " there is not a file uavplan wrote (.uavplan-outputs does not list it): move it or "
                             "choose another --out; nothing was replaced");
    if (status.type() == fs::file_type::regular && !still_as_written(out_, before, name))
      throw OutFolderRefused("--out " + out_ + ": " + name +
                             " there was changed since uavplan wrote it (edited or saved over): it is yours now; "
                             "move it or choose another --out; nothing was replaced");
  }
  std::string manifest;
  for (const auto& name : staged) manifest += name + "\t" + fingerprint(stage_ + "/" + name) + "\n";
  write(kManifest, manifest);
  std::error_code ec;
  for (const auto& name : staged) {
    fs::rename(stage_ + "/" + name, out_ + "/" + name, ec);
    if (ec) throw std::runtime_error("--out " + out_ + ": cannot replace " + name + " (" + ec.message() + ")");
  }
  for (const auto& name : owned) {  // a stale output of the last plan, and only that
    const std::string path = out_ + "/" + name;
    if (!staged.count(name) && still_as_written(out_, before, name) &&
        fs::symlink_status(path, ec).type() == fs::file_type::regular)
      fs::remove(path, ec);
  }
  fs::rename(stage_ + "/" + kManifest, out_ + "/" + kManifest, ec);
  return staged;
}

std::string input_among_outputs(const std::string& out, const std::set<std::string>& names,
                                const std::vector<std::string>& inputs) {
  std::error_code ec;
  for (const auto& name : names) {
    const fs::path target = fs::path(out) / name;
    if (!fs::exists(target, ec)) continue;
    for (const auto& input : inputs)
      if (fs::equivalent(target, input, ec))
        return "--out " + out + ": " + name + " there is an input of this run (" + input +
               "): uavplan would replace it with its own " + name + "; choose another --out";
  }
  return {};
}

std::set<std::string> retire_outputs(const std::string& out) {
  std::error_code ec;
  if (!fs::is_directory(out, ec) || fs::symlink_status(out + "/" + kManifest, ec).type() != fs::file_type::regular)
    return {};
  const FolderLock lock(out);
  const std::map<std::string, std::string> listed = last_written(out);
  std::string pattern = out + "/" + kRetired + "-XXXXXX";
  if (::mkdtemp(pattern.data()) == nullptr) return {};
  std::set<std::string> moved;
  for (const auto& entry : listed) {
    const std::string& name = entry.first;
    const std::string path = out + "/" + name;
    if (fs::symlink_status(path, ec).type() != fs::file_type::regular || !still_as_written(out, listed, name)) continue;
    fs::rename(path, pattern + "/" + name, ec);
    if (!ec) moved.insert(name);
  }
  fs::rename(out + "/" + kManifest, pattern + "/" + kManifest, ec);
  // The retired set replaces the one retired before (a folder only uavplan makes).
  const std::string retired = out + "/" + kRetired;
  if (fs::symlink_status(retired, ec).type() == fs::file_type::directory) fs::remove_all(retired, ec);
  fs::rename(pattern, retired, ec);
  if (ec) fs::remove_all(pattern, ec);
  return moved;
}

}  // namespace uavplan::cli
