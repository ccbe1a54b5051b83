// The `coop` command-line tool. Registers the subcommands (commands.hpp) and is the one place
// that turns exceptions into exit codes:
//   0  success (and --help);
//   2  bad input: a file that cannot be used (coop::io::InputError, one line on stderr naming
//      the file, the key and the reason), an unknown subcommand (named, with the nearest one)
//      or a command line CLI11 cannot parse;
//   1  any other failure;
//   128 + N  stopped by signal N (SIGINT, SIGTERM) after keeping what was complete.
// `coop --version` prints the version and the git revision the build was configured at.
#include <algorithm>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "coop/io/input_error.hpp"
#include "coop/io/interrupt.hpp"

namespace {

constexpr int kExitFailure = 1;
constexpr int kExitBadInput = 2;

#if !defined(COOP_VERSION) || !defined(COOP_GIT_REVISION)
#error "COOP_VERSION and COOP_GIT_REVISION must be defined by the build (app/CMakeLists.txt)"
#endif

/// Levenshtein distance (insertions, deletions, substitutions) between a and b.
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitution = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitution});
    }
  }
  return row[b.size()];
}

/// When the first argument is neither an option nor a subcommand of `app`: the one-line error
/// naming it and the nearest subcommand (edit distance; the first registered on a tie).
/// Empty otherwise.
std::string unknownSubcommandError(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return "";
  const std::string given = argv[1];
  std::string nearest;
  std::size_t nearest_distance = 0;
  for (const CLI::App* command : app.get_subcommands([](const CLI::App*) { return true; })) {
    const std::string& name = command->get_name();
    if (name == given) return "";
    const std::size_t distance = editDistance(given, name);
    if (nearest.empty() || distance < nearest_distance) {
      nearest = name;
      nearest_distance = distance;
    }
  }
  return "coop: error: unknown subcommand '" + given + "'; did you mean '" + nearest + "'?";
}

/// A message as one line (a library's message, e.g. Simbody's, may span several).
std::string oneLine(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"coop: force/position control of cooperative manipulation systems"};
  app.require_subcommand(1);
  coop::cli::registerEvalCommand(app);
  coop::cli::registerVerifyCommand(app);
  coop::cli::registerSimulateCommand(app);
  coop::cli::registerGoldenCommand(app);
  coop::cli::registerSweepCommand(app);
  app.set_version_flag(
      "--version", std::string("coop ") + COOP_VERSION + " (revision " + COOP_GIT_REVISION + ")");

  const std::string unknown = unknownSubcommandError(app, argc, argv);
  if (!unknown.empty()) {
    std::cerr << unknown << '\n';
    return kExitBadInput;
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success))
      return app.exit(e);  // --help or --version: printed on stdout
    std::cerr << "coop: error: " << oneLine(e.what()) << "; see --help\n";
    return kExitBadInput;
  } catch (const coop::io::Interrupted& e) {
    std::cerr << "coop: stopped: " << oneLine(e.what()) << '\n';
    return 128 + e.signal();
  } catch (const coop::io::InputError& e) {
    std::cerr << "coop: error: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "coop: failed: " << oneLine(e.what()) << '\n';
    return kExitFailure;
  }
  return 0;
}
