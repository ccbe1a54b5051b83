// Where coop finds its data (the built-in scenarios and golden trajectories of fixtures/): no
// source path is compiled into a binary. Installed, the data is <prefix>/share/coop/fixtures; in
// the build tree the configure step links <build>/share/coop/fixtures to the source fixtures/.
#pragma once

#include <string>

namespace coop::verification {

/// The data directory (the one holding fixtures/): $COOP_DATA_DIR when set, else the first of
/// `<exe dir>/share/coop` and `<exe dir>/../share/coop` that holds fixtures/ (exe dir: the
/// directory of /proc/self/exe). Throws coop::io::InputError naming the places looked at when
/// there is none.
std::string dataDirectory();

/// `<dataDirectory()>/fixtures/<relative>`.
std::string fixturePath(const std::string& relative);

}  // namespace coop::verification
