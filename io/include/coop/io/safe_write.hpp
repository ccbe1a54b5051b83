// Writing output files so that a planted symlink is never followed, a reader never sees half a
// file, and a set of files is replaced as a whole (docs/security.md, "Safe writes"):
//  - every temporary file is created exclusively (O_CREAT | O_EXCL | O_NOFOLLOW) under a fresh
//    random name in the destination's own directory, then renamed over the destination;
//  - an OutputSet is written into a private staging directory inside the output directory and
//    moved in with SIGINT/SIGTERM blocked, its completion marker (summary.json) last.
#pragma once

#include <string>
#include <vector>

namespace coop::io {

/// Opens a new file for writing; refuses (std::runtime_error naming the path and the reason)
/// when anything exists at `path`, a symlink included. Mode 0644 less the umask.
int createFileExclusively(const std::string& path);

/// Writes `text` to `path` through an exclusively created temporary file beside it and a
/// rename; `sync`: fsync the file before the rename. The temporary is removed on failure.
void writeFileAtomically(const std::string& path, const std::string& text, bool sync = false);

/// A set of output files replacing a previous set in `directory` all-or-nothing.
class OutputSet {
 public:
  /// Creates `directory` (and its parents) when missing and a fresh staging directory inside
  /// it (`.coop-staging-XXXXXX`, mode 0700). `owned` names every file a set may contain: on
  /// commit those not in the new set are removed (no stale file of an older set remains).
  /// Throws std::runtime_error naming the directory when it cannot be used.
  OutputSet(std::string directory, std::vector<std::string> owned);
  /// Removes the staging directory and whatever is in it unless committed.
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  /// The output directory the set replaces files in.
  const std::string& directory() const { return directory_; }
  /// Where the files are written before the commit.
  const std::string& staging() const { return staging_; }
  /// `staging()/name`.
  std::string stagedPath(const std::string& name) const;

  /// Moves the staged `files` into the directory with SIGINT and SIGTERM blocked: removes the
  /// old `marker` first, then the owned files not in `files`, renames the files, `marker`
  /// (one of `files`) last, and removes the staging directory. A reader that finds the marker
  /// finds the whole set it lists.
  void commit(const std::vector<std::string>& files, const std::string& marker);

 private:
  void removeStaging() noexcept;
  std::string directory_;
  std::vector<std::string> owned_;
  std::string staging_;
  bool committed_ = false;
};

}  // namespace coop::io
