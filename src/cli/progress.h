#pragma once
// The progress bar of the commands that can run for seconds (a convert batch, render): on
// standard error, only when it is a terminal, redrawn in place ("\r" and erase-line) and erased
// before anything else is printed and at the end, so a log or a pipe never sees it.

#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <ostream>
#include <string>

namespace povcodec::cli {

class ProgressBar {
 public:
  // Shown only when `enabled` and standard error is a terminal.
  ProgressBar(std::ostream& err, bool enabled)
      : err_(err), on_(enabled && ::isatty(STDERR_FILENO)) {}
  ~ProgressBar() { clear(); }
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  bool on() const { return on_; }
  // "[#####     ] done/total what", redrawn when a thousandth more is done (a map's chunks
  // come thousands a second); not thread-safe: the caller serialises.
  void show(uint64_t done, uint64_t total, const std::string& what = "") {
    if (!on_ || total == 0) return;
    const uint64_t permille = 1000 * std::min(done, total) / total;
    if (shown_ && permille == lastPermille_ && done != total) return;
    lastPermille_ = permille;
    const int width = 40;
    const int filled = static_cast<int>(width * std::min(done, total) / total);
    err_ << "\r\033[K[" << std::string(filled, '#') << std::string(width - filled, ' ') << "] "
         << done << "/" << total << (what.empty() ? "" : " ") << what << std::flush;
    shown_ = true;
  }
  // A line of its own instead of the bar ("reading MAP"), erased like it.
  void status(const std::string& what) {
    if (!on_) return;
    err_ << "\r\033[K" << what << std::flush;
    shown_ = true;
  }
  // Erases the bar (before a line is printed, and at the end).
  void clear() {
    if (shown_) err_ << "\r\033[K" << std::flush;
    shown_ = false;
  }

 private:
  std::ostream& err_;
  bool on_;
  bool shown_ = false;
  uint64_t lastPermille_ = 0;
};

}  // namespace povcodec::cli
