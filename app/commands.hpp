// Subcommands of the `coop` binary. Each lives in its own file (command_<name>.cpp) and
// registers itself on the application with a register<Name>Command function; main.cpp calls
// them all and is the one place that catches exceptions (input errors exit 2, usage errors
// exit 2, anything else exits 1). A command reports bad input by throwing coop::io::InputError
// and writes nothing to stdout before its input is fully validated.
#pragma once

#include <CLI/CLI.hpp>

namespace coop::cli {

/// `coop eval SCENARIO --state STATE`: the reduced model at one state, as JSON on stdout.
void registerEvalCommand(CLI::App& app);

/// `coop verify [--out DIR] [--quick] [--seed N]`: every cross-check, report.md and report.html.
void registerVerifyCommand(CLI::App& app);

/// `coop simulate SCENARIO [--plant ..] [--out DIR] [--seed N] [--noise on|off] [--duration T]`.
void registerSimulateCommand(CLI::App& app);

/// `coop golden [--update] [--dir DIR] [--quick]`: compare with (or regenerate) the golden
/// reference trajectories of fixtures/golden.
void registerGoldenCommand(CLI::App& app);

/// `coop sweep plan SWEEP --out DIR | run DIR [--jobs N] [--shard I/N] | collect DIR |
/// slurm DIR [--array-size K] [--partition P] [--time T]`: studies (docs/sweeps.md).
void registerSweepCommand(CLI::App& app);

}  // namespace coop::cli
