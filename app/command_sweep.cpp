// `coop sweep plan|run|collect|slurm`: studies over many variants of a scenario
// (docs/sweeps.md). The work is coop::study's; this file parses the command lines and prints.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "cli_values.hpp"
#include "commands.hpp"
#include "coop/io/input_error.hpp"
#include "coop/study/collect.hpp"
#include "coop/study/run_directory.hpp"
#include "coop/study/slurm.hpp"

namespace coop::cli {

namespace {

struct SweepOptions {
  std::string sweep;
  std::string directory;
  std::string jobs = "1";
  std::string shard = "0/1";
  std::string array_size = "16";
  std::string partition, time;
  bool quiet = false;  // no progress on stderr
};

std::string ownExecutable() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the coop executable (/proc/self/exe)");
  return self.string();
}

void printMs(const char* what, double seconds, std::size_t runs) {
  std::printf("  %-9s %8.3f ms per run (%.3f s)\n", what, runs ? 1e3 * seconds / double(runs) : 0.0,
              seconds);
}

}  // namespace

void registerSweepCommand(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* sweep = app.add_subcommand(
      "sweep",
      "Studies over many variants of a scenario: plan, run (threads, shards), collect, slurm");
  sweep->require_subcommand(1);

  CLI::App* plan =
      sweep->add_subcommand("plan", "Validate a sweep file and write its run directory");
  plan->add_option("sweep", o->sweep, "sweep file (YAML)")->required();
  plan->add_option("--out", o->directory, "run directory (created)")->required();
  plan->callback([o] {
    std::size_t runs = 0;
    const bool written = study::planSweep(o->sweep, o->directory, runs);
    std::cout << "coop sweep plan: " << runs << " runs "
              << (written ? "planned in " : "already planned (same sweep) in ") << o->directory
              << '\n';
  });

  CLI::App* run =
      sweep->add_subcommand("run", "Run the unfinished runs of a run directory (or one shard)");
  run->add_option("directory", o->directory, "run directory (coop sweep plan)")->required();
  run->add_option("--jobs", o->jobs, "worker threads, 1 to 1024 (each run is single-threaded)");
  run->add_option("--shard", o->shard, "I/N: only the runs whose index is I modulo N");
  run->add_flag("--quiet", o->quiet, "no progress line on stderr");
  run->callback([o] {
    const auto jobs = static_cast<unsigned>(optionInteger("--jobs", o->jobs, 1, 1024));
    const study::Shard shard = study::parseShard(o->shard, "--shard");
    const study::RunStatistics s =
        study::runSweep(o->directory, jobs, shard, io::progressMode(o->quiet));
    std::printf(
        "coop sweep run: shard %zu/%zu: %zu runs, %zu finished before, %zu run now (%zu "
        "succeeded) in %.3f s with %u jobs\n",
        shard.index, shard.count, s.shard_runs, s.skipped, s.ran, s.succeeded, s.wall_seconds,
        jobs);
    std::printf("  open      %8.3f s (read and check the run directory)\n", s.open_seconds);
    printMs("derive", s.derive_seconds, s.ran);
    printMs("simulate", s.simulate_seconds, s.ran);
    printMs("write", s.write_seconds, s.ran);
  });

  CLI::App* collect =
      sweep->add_subcommand("collect", "Merge the runs into results.csv and a report");
  collect->add_option("directory", o->directory, "run directory")->required();
  collect->callback([o] {
    const study::CollectSummary c = study::collectSweep(o->directory);
    std::cout << "coop sweep collect: " << c.runs << " runs, " << c.finished << " finished, "
              << c.succeeded << " succeeded, " << c.missing << " missing; results.csv, report.md "
              << "and report.html in " << o->directory << '\n';
  });

  CLI::App* slurm = sweep->add_subcommand(
      "slurm", "Write sbatch scripts: the shards as a job array, then collect");
  slurm->add_option("directory", o->directory, "run directory")->required();
  slurm->add_option("--array-size", o->array_size,
                    "array tasks K, 1 to 100000 (shards; at most the run count)");
  slurm->add_option("--partition", o->partition, "Slurm partition");
  slurm->add_option("--time", o->time, "time limit per array task (e.g. 00:30:00)");
  slurm->callback([o] {
    study::SlurmOptions s;
    s.array_size =
        static_cast<std::size_t>(optionInteger("--array-size", o->array_size, 1, 100000));
    s.partition = o->partition;
    s.time = o->time;
    s.coop_binary = ownExecutable();
    const std::vector<std::string> files = study::writeSlurmScripts(o->directory, s);
    std::cout << "coop sweep slurm: wrote";
    for (const std::string& f : files) std::cout << ' ' << f;
    std::cout << "; submit with: sh " << files.back() << '\n';
  });
}

}  // namespace coop::cli
