#include "coop/io/safe_write.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <random>
#include <stdexcept>

#include "coop/io/interrupt.hpp"

namespace coop::io {

namespace fs = std::filesystem;

namespace {

std::string failure(const std::string& what, const std::string& path) {
  return "cannot " + what + " " + path + ": " + std::strerror(errno);
}

/// Six random letters and digits.
std::string randomSuffix() {
  static std::atomic<unsigned> counter{0};
  static const char alphabet[] = "abcdefghijklmnopqrstuvwxyz0123456789";
  std::random_device device;
  std::uint64_t bits = (static_cast<std::uint64_t>(device()) << 32) ^ device() ^
                       (static_cast<std::uint64_t>(::getpid()) << 16) ^ counter++;
  std::string s;
  for (int i = 0; i < 6; ++i, bits /= 36) s += alphabet[bits % 36];
  return s;
}

void writeAll(int fd, const std::string& text, const std::string& path) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(failure("write", path));
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace

int createFileExclusively(const std::string& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(failure("create", path));
  return fd;
}

void writeFileAtomically(const std::string& path, const std::string& text, bool sync) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; fd < 0; ++attempt) {
    tmp = (dir / ("." + target.filename().string() + ".tmp-" + randomSuffix())).string();
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0 && (errno != EEXIST || attempt >= 100))
      throw std::runtime_error(failure("create", tmp));
  }
  try {
    writeAll(fd, text, tmp);
    if (sync && ::fsync(fd) != 0) throw std::runtime_error(failure("sync", tmp));
    if (::close(fd) != 0) {
      fd = -1;
      throw std::runtime_error(failure("write", tmp));
    }
    fd = -1;
    if (::rename(tmp.c_str(), path.c_str()) != 0)
      throw std::runtime_error(failure("rename " + tmp + " to", path));
  } catch (...) {
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
}

// ---------------------------------------------------------------------------------------
// OutputSet

OutputSet::OutputSet(std::string directory, std::vector<std::string> owned)
    : directory_(std::move(directory)), owned_(std::move(owned)) {
  std::error_code ec;
  fs::create_directories(directory_, ec);
  if (ec || !fs::is_directory(directory_))
    throw std::runtime_error("cannot create the output directory " + directory_ +
                             (ec ? ": " + ec.message() : ": not a directory"));
  std::string pattern = (fs::path(directory_) / ".coop-staging-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr)
    throw std::runtime_error(failure("create a staging directory in", directory_));
  staging_ = pattern;
}

OutputSet::~OutputSet() {
  if (!committed_) removeStaging();
}

std::string OutputSet::stagedPath(const std::string& name) const {
  return (fs::path(staging_) / name).string();
}

void OutputSet::removeStaging() noexcept {
  // Only the staging directory's own entries (never following a symlink: remove_all does not).
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void OutputSet::commit(const std::vector<std::string>& files, const std::string& marker) {
  const SignalBlock block;  // the moves below are not cut in half by Ctrl-C
  const fs::path dir(directory_);
  auto remove = [&](const std::string& name) {
    const std::string path = (dir / name).string();
    if (::unlink(path.c_str()) != 0 && errno != ENOENT)
      throw std::runtime_error(failure("remove", path));
  };
  remove(marker);
  for (const std::string& name : owned_)
    if (std::find(files.begin(), files.end(), name) == files.end()) remove(name);
  auto move = [&](const std::string& name) {
    const std::string to = (dir / name).string();
    if (::rename(stagedPath(name).c_str(), to.c_str()) != 0)
      throw std::runtime_error(failure("move " + stagedPath(name) + " to", to));
  };
  for (const std::string& name : files)
    if (name != marker) move(name);
  if (std::find(files.begin(), files.end(), marker) != files.end()) move(marker);
  committed_ = true;
  removeStaging();
}

}  // namespace coop::io
