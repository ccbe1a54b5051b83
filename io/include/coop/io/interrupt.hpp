// SIGINT and SIGTERM as a request to stop: while an InterruptGuard lives, the signals only set
// a flag that long loops (the closed loop, a child process) poll, so a run can stop cleanly,
// keep what is complete and remove its temporary files.
#pragma once

#include <csignal>
#include <stdexcept>
#include <string>

namespace coop::io {

/// Installs flag-setting handlers for SIGINT and SIGTERM; restores the previous ones when
/// destroyed. Not nestable with a different owner of these signals. The first signal also
/// starts a 5 s grace period (SIGALRM): a run that has not stopped by then is ended by the
/// signal's default action (its staging directory stays; the previous outputs are untouched).
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
  struct sigaction previous_alarm_ {};
};

/// The signal (SIGINT or SIGTERM) received while a guard was installed, 0 if none.
int interruptSignal();

/// "SIGINT", "SIGTERM" or "signal N".
std::string signalName(int signal);

/// Thrown where a stop was requested; the CLI exits with 128 + signal().
class Interrupted : public std::runtime_error {
 public:
  /// @param signal the signal that asked for the stop (SIGINT, SIGTERM)
  /// @param what   the one-line message the CLI prints
  explicit Interrupted(int signal, const std::string& what);
  /// The signal that asked for the stop.
  int signal() const { return signal_; }

 private:
  int signal_;
};

/// Blocks SIGINT, SIGTERM and SIGALRM (the grace period) for its lifetime (a commit that must not
/// be cut in half); a signal arriving meanwhile is delivered when it ends.
class SignalBlock {
 public:
  SignalBlock();
  ~SignalBlock();
  SignalBlock(const SignalBlock&) = delete;
  SignalBlock& operator=(const SignalBlock&) = delete;

 private:
  sigset_t previous_{};
};

}  // namespace coop::io
