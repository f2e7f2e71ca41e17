#pragma once
// A one-line progress bar on stderr, drawn only when stderr is a terminal.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace uavplan::cli {

class ProgressBar {
 public:
  ProgressBar(std::string label, int total) : label_(std::move(label)), total_(total), enabled_(::isatty(2) != 0) {}
  ~ProgressBar() { finish(); }
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void update(int done, double best) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (done < total_ && now - last_ < std::chrono::milliseconds(50)) return;  // ~20 redraws/s at most
    last_ = now;
    constexpr int width = 30;
    const int filled = total_ > 0 ? done * width / total_ : width;
    std::fprintf(stderr, "\r%s [%s%s] %d/%d  best %.3f", label_.c_str(),
                 std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(width - filled), '.').c_str(), done, total_, best);
    std::fflush(stderr);
    drawn_ = true;
  }
  void finish() {
    if (drawn_) std::fputc('\n', stderr);
    drawn_ = false;
  }

 private:
  std::string label_;
  int total_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace uavplan::cli
