#include "coop/study/slurm.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

#include "coop/io/input_error.hpp"
#include "coop/sim/output.hpp"
#include "coop/study/run_directory.hpp"

namespace coop::study {

namespace fs = std::filesystem;

std::string shellQuoted(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

namespace {

/// Values that go into #SBATCH lines unquoted: plain names and times only.
void requirePlain(const std::string& value, const std::string& option) {
  const bool plain = std::all_of(value.begin(), value.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ||
           c == ':' || c == ',';
  });
  if (!plain)
    throw io::InputError(option, "",
                         "'" + value + "': only letters, digits and _ - . : , are accepted");
}

/// A time limit as sbatch reads it: MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS (each
/// field a whole number of at most 9 digits; a field after the first below 60, the hours after
/// a day count below 24), or UNLIMITED / INFINITE.
void requireSlurmTime(const std::string& value, const std::string& option) {
  if (value.empty() || value == "UNLIMITED" || value == "INFINITE") return;
  const auto refuse = [&] {
    throw io::InputError(
        option, "",
        "'" + value +
            "': expected a time limit MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM or "
            "D-HH:MM:SS (whole numbers; hours after D- below 24, minutes and seconds "
            "below 60)");
  };
  std::vector<std::string> fields;
  const std::size_t dash = value.find('-');
  std::string rest = dash == std::string::npos ? value : value.substr(dash + 1);
  for (std::size_t start = 0;;) {
    const std::size_t colon = rest.find(':', start);
    fields.push_back(rest.substr(start, colon - start));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  if (dash != std::string::npos) fields.insert(fields.begin(), value.substr(0, dash));
  std::vector<long> numbers;
  for (const std::string& f : fields) {
    if (f.empty() || f.size() > 9 || !std::all_of(f.begin(), f.end(), [](char c) {
          return std::isdigit(static_cast<unsigned char>(c));
        }))
      refuse();
    numbers.push_back(std::stol(f));
  }
  const std::size_t first_below_60 = dash == std::string::npos ? 1 : 2;
  if (fields.size() > (dash == std::string::npos ? 3u : 4u)) refuse();
  if (dash != std::string::npos && numbers[1] >= 24) refuse();
  for (std::size_t i = first_below_60; i < numbers.size(); ++i)
    if (numbers[i] >= 60) refuse();
}

}  // namespace

std::vector<std::string> writeSlurmScripts(const std::string& directory, SlurmOptions o) {
  if (o.array_size == 0) throw io::InputError("--array-size", "", "must be >= 1");
  requirePlain(o.partition, "--partition");
  requireSlurmTime(o.time, "--time");
  const RunDirectory rd = openRunDirectory(directory);
  const std::size_t k = std::max<std::size_t>(1, std::min(o.array_size, rd.plan.rows.size()));
  const std::string dir = fs::absolute(directory).lexically_normal().string();
  const std::string coop = shellQuoted(o.coop_binary);
  const std::string quoted_dir = shellQuoted(dir);
  std::string common;
  if (!o.partition.empty()) common += "#SBATCH --partition=" + o.partition + "\n";

  std::string array = "#!/bin/sh\n# coop sweep: one shard of " + std::to_string(k) +
                      " per array task (submit with slurm/submit.sh, from anywhere)\n"
                      "#SBATCH --job-name=coop-sweep\n#SBATCH --array=0-" +
                      std::to_string(k - 1) +
                      "\n#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n"
                      "#SBATCH --output=slurm/shard-%a.out\n" +
                      common;
  if (!o.time.empty()) array += "#SBATCH --time=" + o.time + "\n";
  array += "set -eu\nexec " + coop + " sweep run " + quoted_dir +
           " --jobs 1 --shard \"$SLURM_ARRAY_TASK_ID/" + std::to_string(k) + "\"\n";

  const std::string collect =
      "#!/bin/sh\n# coop sweep: merges the runs once the array has succeeded\n"
      "#SBATCH --job-name=coop-sweep-collect\n#SBATCH --ntasks=1\n"
      "#SBATCH --output=slurm/collect.out\n" +
      common + "set -eu\nexec " + coop + " sweep collect " + quoted_dir + "\n";

  const std::string submit =
      "#!/bin/sh\n# Submits the shards as a job array and the collection after it (afterok).\n"
      "set -eu\ncd " +
      quoted_dir +
      "\n"
      "array=$(sbatch --parsable slurm/array.sbatch)\narray=${array%%;*}\n"
      "collect=$(sbatch --parsable --dependency=afterok:\"$array\" slurm/collect.sbatch)\n"
      "collect=${collect%%;*}\necho \"$array $collect\"\n";

  const fs::path slurm = fs::path(directory) / "slurm";
  std::error_code ec;
  fs::create_directories(slurm, ec);
  std::vector<std::string> files;
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"array.sbatch", array},
                                   {"collect.sbatch", collect},
                                   {"submit.sh", submit}}) {
    const std::string path = (slurm / name).string();
    sim::writeFileAtomically(path, text);
    fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                    fs::perm_options::add, ec);
    files.push_back(path);
  }
  return files;
}

}  // namespace coop::study
