#pragma once
// Files written whole and checked: every write, flush, fsync and rename is checked,
// a failure is one WriteError naming the file and the cause ("No space left on
// device"), and a file is written to a temporary name and renamed, so a kill or a
// full disk never leaves half a file under the real name.
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hns {

// A write that failed or came up short (a full disk, above all): "path: cause".
struct WriteError : std::runtime_error {
  WriteError(const std::string& message, int err) : std::runtime_error(message), error(err) {}
  int error;  // the errno that stopped it
};

// "path: <what>: <strerror(err)>", the one line of a failed write.
std::string write_failure(const std::string& path, const std::string& what, int err);

// ": <strerror(err)>", or `otherwise` where err is 0: the cause a library's failed
// call left in errno (HDF5, a video encoder), appended to its one line.
std::string io_cause(int err, const char* otherwise = "");

// Removes `path` (a file or a folder) when it goes out of scope unless `done` was
// set: a temporary output of a step that failed part-way.
struct RemoveOnFailure {
  std::string path;
  bool done = false;
  ~RemoveOnFailure() {
    std::error_code ec;
    if (!done) std::filesystem::remove_all(path, ec);
  }
};

// The whole file, or nothing when it cannot be opened.
std::optional<std::string> read_file(const std::string& path);

// The train run folder a policy path belongs to (the folder holding its config.yaml):
// the path itself (RUN), the checkpoint's folder (RUN/policy.pt), or the run above a
// stage's checkpoint (RUN/stages/NAME/best.pt); nothing for any other path.
std::optional<std::string> run_folder_of(const std::string& policy_path);

// Writes `bytes` to "<path>.tmp", fsyncs it and renames it over `path`; on any
// failure removes the temporary and throws WriteError (`path` keeps what it held).
void write_file_atomically(const std::string& path, std::string_view bytes);

// Writes `bytes` to `path` directly (no temporary, no fsync), checked; a failure
// removes the file and throws WriteError. For files inside a temporary folder.
void write_file_checked(const std::string& path, std::string_view bytes);

// Several files as one step: every temporary is written and flushed before the
// first rename, so a full disk leaves all of them as they were (a checkpoint and
// its optimiser never come from two epochs). Throws WriteError.
void write_files_atomically(const std::vector<std::pair<std::string, std::string>>& files);

// Copies a file whole (read, then written atomically); throws WriteError, or
// std::runtime_error when `from` cannot be read.
void copy_file_atomically(const std::string& from, const std::string& to);

// Appends `bytes` with one checked write; a short write is cut back off, so the
// file never ends in half a line. Throws WriteError.
void append_to_file(const std::string& path, std::string_view bytes);

// Renames, or throws WriteError naming both files.
void rename_file(const std::string& from, const std::string& to);

// Flushes a finished file to the device (fsync), or throws WriteError: a file
// written by a library (HDF5, a video encoder) is checked before it is renamed.
void sync_file(const std::string& path);

}  // namespace hns
