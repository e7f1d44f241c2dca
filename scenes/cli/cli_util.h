// What the `tessera` subcommands share: the progress bar on stderr and the extension test of
// output paths.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

/// The extension of `path`, lower-cased (".png").
inline std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

/// A progress bar on stderr for work that takes more than about a second (`delay`): drawn only
/// when enabled (stderr is a terminal and not --quiet) and only once the delay has passed; erased
/// when done.
class ProgressBar {
 public:
  ProgressBar(bool enabled, std::string label,
              std::chrono::milliseconds delay = std::chrono::milliseconds(1000))
      : enabled_(enabled), label_(std::move(label)), delay_(delay) {}
  ~ProgressBar() { finish(); }
  void update(double fraction) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - start_ < delay_) return;
    if (shown_ && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    shown_ = true;
    const int width = 30, filled = std::clamp(int(fraction * width + 0.5), 0, width);
    std::fprintf(stderr, "\r%s [%s%s] %3d%%", label_.c_str(),
                 std::string(size_t(filled), '#').c_str(),
                 std::string(size_t(width - filled), ' ').c_str(), int(fraction * 100.0 + 0.5));
    std::fflush(stderr);
  }
  void finish() {
    if (shown_) std::fprintf(stderr, "\r\033[K");
    shown_ = false;
  }

 private:
  bool enabled_;
  std::string label_;
  std::chrono::milliseconds delay_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_;
};
