// The `coop` command-line tool. Registers the subcommands (commands.hpp) and is the one place
// that turns exceptions into exit codes:
//   0  success (and --help);
//   2  bad input: a file that cannot be used (coop::io::InputError, one line on stderr naming
//      the file, the key and the reason) or a command line CLI11 cannot parse;
//   1  any other failure;
//   128 + N  stopped by signal N (SIGINT, SIGTERM) after keeping what was complete.
#include <exception>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "coop/io/input_error.hpp"
#include "coop/io/interrupt.hpp"

namespace {

constexpr int kExitFailure = 1;
constexpr int kExitBadInput = 2;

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

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help, or the usage error to stderr
    return code == static_cast<int>(CLI::ExitCodes::Success) ? code : kExitBadInput;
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
