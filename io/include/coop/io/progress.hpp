// Progress of long work on stderr: one updating line on a terminal, a plain line at most
// every `plain_interval` of wall time otherwise (pipes, CI, logs), nothing when quiet. Never
// on stdout, never in an output file.
#pragma once

#include <chrono>
#include <cstdio>
#include <functional>
#include <string>

namespace coop::io {

/// How progress is shown.
enum class ProgressMode {
  Automatic,  ///< Terminal when stderr is a terminal, else Plain
  Terminal,   ///< one line rewritten in place (carriage return), at most 10 times a second
  Plain,      ///< a full line at most every plain_interval seconds of wall time
  Quiet,      ///< nothing
};

/// Reports the progress of one piece of work of known size (simulated seconds, checks, runs).
///
/// update() is cheap when nothing is printed: one clock read and a comparison, so it may be
/// called every control period. The clock is injectable for tests.
class ProgressReporter {
 public:
  using Clock = std::function<double()>;  ///< wall time [s], monotonic

  /// @param label  what is running, e.g. "simulate reference" (first word of every line)
  /// @param total  the size of the work in `unit`s (> 0)
  /// @param unit   the unit of `total` shown after the numbers, e.g. "s" or "checks"
  /// @param mode   how to show it; Automatic looks at stderr
  /// @param stream where to write (stderr; tests pass a temporary file)
  /// @param clock  wall time; defaults to std::chrono::steady_clock
  ProgressReporter(std::string label, double total, std::string unit,
                   ProgressMode mode = ProgressMode::Automatic, std::FILE* stream = stderr,
                   Clock clock = {});
  ~ProgressReporter();
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  /// Work done so far (0 <= done <= total) and, optionally, what is being done now.
  void update(double done, const std::string& what = std::string());
  /// Ends the line (terminal) or, when a plain line was printed, prints the closing line with
  /// the total time taken (plain work shorter than plain_interval prints nothing).
  void finish();

  /// The mode in effect (Automatic resolved).
  ProgressMode mode() const { return mode_; }
  /// Seconds between plain lines.
  static constexpr double plain_interval = 10.0;
  /// Seconds between terminal redraws.
  static constexpr double terminal_interval = 0.1;

 private:
  void print(double done, const std::string& what, bool final_line);

  std::string label_;
  double total_;
  std::string unit_;
  ProgressMode mode_;
  std::FILE* stream_;
  Clock clock_;
  double start_ = 0.0;
  double next_print_ = 0.0;
  bool finished_ = false;
  bool printed_ = false;  ///< a line was printed
  std::size_t last_width_ = 0;
};

/// The mode a command's --quiet flag selects: Quiet, or Automatic.
inline ProgressMode progressMode(bool quiet) {
  return quiet ? ProgressMode::Quiet : ProgressMode::Automatic;
}

}  // namespace coop::io
