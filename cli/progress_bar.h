#pragma once
// A progress bar on standard error: "[=====>    ]  45%  90000/200000 faces  31200/s  0:03 left".
// It is drawn when standard error is a terminal, or when forced; it redraws in place with a
// carriage return, at most kRedrawsPerSecond times a second, and always at done == total.
#include <chrono>
#include <cstdint>
#include <string>

namespace fdtess::cli {

// --progress / --no-progress; kAuto draws only on a terminal.
enum class ProgressMode { kAuto, kAlways, kNever };

// Whether a bar is drawn in this mode: kAuto asks whether standard error is a terminal.
bool progress_enabled(ProgressMode mode);

class ProgressBar {
 public:
  // Redraws are limited so that a fast run spends nothing on them and a terminal keeps up.
  static constexpr int kRedrawsPerSecond = 10;

  // `unit` names what is counted ("faces", "inputs"). A disabled bar draws nothing.
  ProgressBar(std::string unit, bool enabled);
  ~ProgressBar();  // ends the bar's line if one was drawn
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  bool enabled() const { return enabled_; }
  // Shows `done` of `total`; the first call, done == total, and a call after clear() always draw.
  void update(std::uint64_t done, std::uint64_t total);
  // Erases the bar so that a message can be printed; the next update() draws it again.
  void clear();
  // Ends the bar's line, leaving it on screen.
  void finish();

 private:
  void draw(std::uint64_t done, std::uint64_t total);

  std::string unit_;
  bool enabled_;
  bool drawn_ = false;      // a bar is on the current line
  bool started_ = false;    // the clock runs from the first update
  std::size_t width_ = 0;   // characters of the last drawing, to blank a shorter one
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace fdtess::cli
