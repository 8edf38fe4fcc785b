#include "progress_bar.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>

namespace fdtess::cli {
namespace {

// Columns of the terminal on standard error; 80 when it is not one.
std::size_t terminal_columns() {
  struct winsize ws {};
  if (::ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0) return ws.ws_col;
  return 80;
}

// "0:42", "12:05", "3:02:10".
std::string clock_text(double seconds) {
  const auto s = static_cast<long long>(seconds + 0.5);
  char text[32];
  if (s >= 3600)
    std::snprintf(text, sizeof text, "%lld:%02lld:%02lld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(text, sizeof text, "%lld:%02lld", s / 60, s % 60);
  return text;
}

// "950", "31.2k", "4.10M": a rate, short.
std::string short_number(double v) {
  char text[32];
  if (v >= 1e6)
    std::snprintf(text, sizeof text, "%.2fM", v / 1e6);
  else if (v >= 1e4)
    std::snprintf(text, sizeof text, "%.1fk", v / 1e3);
  else
    std::snprintf(text, sizeof text, "%.0f", v);
  return text;
}

}  // namespace

bool progress_enabled(ProgressMode mode) {
  if (mode == ProgressMode::kAuto) return ::isatty(STDERR_FILENO) == 1;
  return mode == ProgressMode::kAlways;
}

ProgressBar::ProgressBar(std::string unit, bool enabled) : unit_(std::move(unit)), enabled_(enabled) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(std::uint64_t done, std::uint64_t total) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!started_) {
    started_ = true;
    start_ = now;
  } else if (drawn_ && done < total &&
             now - last_draw_ < std::chrono::milliseconds(1000 / kRedrawsPerSecond)) {
    return;
  }
  last_draw_ = now;
  draw(done, total);
}

void ProgressBar::draw(std::uint64_t done, std::uint64_t total) {
  const double elapsed = std::chrono::duration<double>(last_draw_ - start_).count();
  const double fraction = total ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
  // Rounded down, so that 100% means done.
  const int percent = static_cast<int>(std::min(fraction, 1.0) * 100.0);
  std::string tail = "  " + std::to_string(percent) + "%  " + std::to_string(done) + "/" +
                     std::to_string(total) + " " + unit_;
  if (elapsed >= 0.5 && done > 0) {
    const double rate = static_cast<double>(done) / elapsed;
    tail += "  " + short_number(rate) + "/s";
    tail += done < total ? "  " + clock_text(static_cast<double>(total - done) / rate) + " left"
                         : "  " + clock_text(elapsed);
  }
  // The bar takes what the text leaves of the line, within limits that keep it readable.
  const std::size_t columns = terminal_columns();
  const std::size_t room = columns > tail.size() + 3 ? columns - tail.size() - 3 : 0;
  const std::size_t inner = std::clamp<std::size_t>(room, 10, 40);
  const auto filled = static_cast<std::size_t>(std::min(fraction, 1.0) * static_cast<double>(inner));
  // Appended piece by piece: GCC 12 warned (-Wrestrict) on the inlined operator+ chain.
  std::string line = "[";
  line.append(filled, '=');
  if (filled < inner) {
    line += '>';
    line.append(inner - filled - 1, ' ');
  }
  line += ']';
  line += tail;
  const std::size_t width = line.size();
  if (width < width_) line += std::string(width_ - width, ' ');
  width_ = width;
  std::cerr << '\r' << line << std::flush;
  drawn_ = true;
}

void ProgressBar::clear() {
  if (!drawn_) return;
  std::cerr << '\r' << std::string(width_, ' ') << '\r' << std::flush;
  drawn_ = false;
  width_ = 0;
}

void ProgressBar::finish() {
  if (!drawn_) return;
  std::cerr << '\n' << std::flush;
  drawn_ = false;
  width_ = 0;
}

}  // namespace fdtess::cli
