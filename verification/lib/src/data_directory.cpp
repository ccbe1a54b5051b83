#include "coop/verification/data_directory.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "coop/io/input_error.hpp"

namespace coop::verification {

namespace fs = std::filesystem;

std::string dataDirectory() {
  const char* env = std::getenv("COOP_DATA_DIR");
  if (env != nullptr && *env != '\0') {
    if (!fs::is_directory(fs::path(env) / "fixtures"))
      throw io::InputError("COOP_DATA_DIR", "", std::string(env) + " holds no fixtures/ folder");
    return env;
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw io::InputError("/proc/self/exe", "", "cannot be read: set COOP_DATA_DIR");
  const fs::path dir = exe.parent_path();
  for (const fs::path& candidate : {dir / "share" / "coop", dir.parent_path() / "share" / "coop"})
    if (fs::is_directory(candidate / "fixtures", ec)) return candidate.lexically_normal().string();
  throw io::InputError("data directory", "",
                       "no fixtures/ in " + (dir / "share/coop").string() + " or " +
                           (dir.parent_path() / "share/coop").string() +
                           " (set COOP_DATA_DIR to the directory holding fixtures/)");
}

std::string fixturePath(const std::string& relative) {
  return (fs::path(dataDirectory()) / "fixtures" / relative).string();
}

}  // namespace coop::verification
