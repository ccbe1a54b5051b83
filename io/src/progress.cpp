#include "coop/io/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace coop::io {

namespace {

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// "1 h 02 min", "3 min 05 s", "42 s".
std::string formatDuration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buffer[48];
  if (s >= 3600) {
    std::snprintf(buffer, sizeof buffer, "%ld h %02ld min", s / 3600, (s % 3600) / 60);
  } else if (s >= 60) {
    std::snprintf(buffer, sizeof buffer, "%ld min %02ld s", s / 60, s % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%ld s", s);
  }
  return buffer;
}

}  // namespace

ProgressReporter::ProgressReporter(std::string label, double total, std::string unit,
                                   ProgressMode mode, std::FILE* stream, Clock clock)
    : label_(std::move(label)),
      total_(total > 0.0 ? total : 1.0),
      unit_(std::move(unit)),
      mode_(mode),
      stream_(stream),
      clock_(clock ? std::move(clock) : Clock(steadySeconds)) {
  if (mode_ == ProgressMode::Automatic) {
    mode_ = (stream_ != nullptr && isatty(fileno(stream_))) ? ProgressMode::Terminal
                                                            : ProgressMode::Plain;
  }
  start_ = clock_();
  // A plain log gets its first line after one interval: short work prints nothing but the end.
  next_print_ = start_ + (mode_ == ProgressMode::Plain ? plain_interval : 0.0);
}

ProgressReporter::~ProgressReporter() {
  if (!finished_ && mode_ == ProgressMode::Terminal && last_width_ > 0) {
    std::fputc('\n', stream_);
    std::fflush(stream_);
  }
}

void ProgressReporter::update(double done, const std::string& what) {
  if (mode_ == ProgressMode::Quiet || finished_) return;
  const double now = clock_();
  if (now < next_print_) return;
  next_print_ = now + (mode_ == ProgressMode::Plain ? plain_interval : terminal_interval);
  print(done, what, false);
}

void ProgressReporter::finish() {
  if (mode_ == ProgressMode::Quiet || finished_) return;
  // Work that ended before the first plain line leaves a log untouched.
  if (mode_ == ProgressMode::Terminal || printed_) print(total_, std::string(), true);
  finished_ = true;
}

void ProgressReporter::print(double done, const std::string& what, bool final_line) {
  const double now = clock_();
  const double elapsed = now - start_;
  const double fraction = std::clamp(done / total_, 0.0, 1.0);
  char numbers[160];
  if (final_line) {
    std::snprintf(numbers, sizeof numbers, "%s: done, %g %s in %s", label_.c_str(), total_,
                  unit_.c_str(), formatDuration(elapsed).c_str());
  } else {
    const std::string eta = fraction > 0.0 && elapsed > 0.0
                                ? formatDuration(elapsed * (1.0 - fraction) / fraction)
                                : std::string("?");
    std::snprintf(numbers, sizeof numbers, "%s: %.4g / %g %s (%3.0f %%), ETA %s", label_.c_str(),
                  done, total_, unit_.c_str(), 100.0 * fraction, eta.c_str());
  }
  std::string line = numbers;
  if (!what.empty()) line += ": " + what;
  if (mode_ == ProgressMode::Terminal) {
    const std::size_t width = line.size();
    if (width < last_width_) line.append(last_width_ - width, ' ');  // erase the longer line
    last_width_ = width;
    std::fputc('\r', stream_);
    std::fputs(line.c_str(), stream_);
    if (final_line) std::fputc('\n', stream_);
  } else {
    std::fputs(line.c_str(), stream_);
    std::fputc('\n', stream_);
  }
  std::fflush(stream_);
  printed_ = true;
}

}  // namespace coop::io
