// Starting external programs (gnuplot, git, the coop binary in tests) without a shell: the
// program and its arguments are an argument vector handed to execvp, so no text given by a
// user (an output path, a scenario path) is ever parsed as a command line.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace coop::io {

/// How runProcess starts the child: its stdin, working directory, environment, and what
/// happens on SIGINT/SIGTERM.
struct ProcessOptions {
  std::string input;              ///< written to the child's stdin (then closed)
  std::string working_directory;  ///< the child's working directory (empty: the caller's)
  /// Extra environment entries `NAME=value` for the child (added to or replacing the caller's).
  std::vector<std::string> environment;
  /// Stop the child (SIGTERM, then SIGKILL) and throw Interrupted when SIGINT/SIGTERM reached
  /// this process during the run (see interrupt.hpp).
  bool stop_on_interrupt = true;
  /// Called in the parent with the child's process id once it is started.
  std::function<void(int pid)> on_start;
};

/// What the child did: how it ended and everything it wrote.
struct ProcessResult {
  int exit_code = -1;   ///< the child's exit status, -1 when a signal ended it
  int term_signal = 0;  ///< the signal that ended it, 0 when it exited
  std::string out;      ///< everything it wrote to stdout
  std::string err;      ///< everything it wrote to stderr
};

/// Runs `argv[0]` (looked up in PATH) with the arguments `argv[1..]`, feeding `options.input`
/// and collecting stdout and stderr, and waits for it. Throws std::runtime_error when the
/// program cannot be started (the message names it and the reason).
ProcessResult runProcess(const std::vector<std::string>& argv, const ProcessOptions& options = {});

}  // namespace coop::io
