#include "hns/util/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace hns {

namespace {

// Closes a descriptor once; close's own error (NFS, a full disk) is the caller's to check.
struct Descriptor {
  int fd = -1;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
  int release() {
    const int f = fd;
    fd = -1;
    return f;
  }
};

// Writes all of `bytes`, retrying short writes; returns 0 or the errno that stopped it.
int write_all(int fd, std::string_view bytes) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    if (n == 0) return ENOSPC;  // a device that takes nothing more is full
    done += static_cast<size_t>(n);
  }
  return 0;
}

int checked_close(Descriptor& d) { return ::close(d.release()) == 0 ? 0 : errno; }

// `what` is a plain string: nothing allocates (and may touch errno) before errno is read.
[[noreturn]] void fail(const std::string& path, const char* what, int err) {
  throw WriteError(write_failure(path, what, err), err);
}

}  // namespace

std::string write_failure(const std::string& path, const std::string& what, int err) {
  return path + ": " + what + ": " + std::strerror(err);
}

std::string io_cause(int err, const char* otherwise) {
  return err != 0 ? std::string(": ") + std::strerror(err) : std::string(otherwise);
}

std::optional<std::string> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::optional<std::string> run_folder_of(const std::string& policy_path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path at = fs::is_directory(policy_path, ec) ? fs::path(policy_path) : fs::path(policy_path).parent_path();
  for (const fs::path& run : {at, at.parent_path().parent_path()}) {
    const fs::path dir = run.empty() ? fs::path(".") : run;
    if (fs::is_regular_file(dir / "config.yaml", ec)) return dir.string();
  }
  return std::nullopt;
}

namespace {

// Writes and flushes "<path>.tmp"; on failure removes it and throws.
void write_temporary(const std::string& path, std::string_view bytes) {
  const std::string tmp = path + ".tmp";
  Descriptor d{::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644)};
  if (d.fd < 0) fail(tmp, "cannot create", errno);
  // Every step checked; the temporary goes with any failure.
  int err = write_all(d.fd, bytes);
  const char* step = "cannot write";
  if (err == 0 && ::fsync(d.fd) != 0) err = errno, step = "cannot flush to the device";
  if (err == 0) {
    if ((err = checked_close(d)) != 0) step = "cannot close";
  }
  if (err == 0) return;
  if (d.fd >= 0) ::close(d.release());
  ::unlink(tmp.c_str());
  fail(path, step, err);
}

void rename_temporary(const std::string& path) {
  const std::string tmp = path + ".tmp";
  if (::rename(tmp.c_str(), path.c_str()) == 0) return;
  const int err = errno;
  ::unlink(tmp.c_str());
  fail(path, "cannot rename its temporary", err);
}

}  // namespace

void write_file_atomically(const std::string& path, std::string_view bytes) {
  write_temporary(path, bytes);
  rename_temporary(path);
}

void write_file_checked(const std::string& path, std::string_view bytes) {
  Descriptor d{::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644)};
  if (d.fd < 0) fail(path, "cannot create", errno);
  int err = write_all(d.fd, bytes);
  if (err == 0 && (err = checked_close(d)) == 0) return;
  if (d.fd >= 0) ::close(d.release());
  ::unlink(path.c_str());
  fail(path, "cannot write", err);
}

void write_files_atomically(const std::vector<std::pair<std::string, std::string>>& files) {
  size_t written = 0;
  try {
    for (; written < files.size(); ++written) write_temporary(files[written].first, files[written].second);
  } catch (const WriteError&) {
    for (size_t i = 0; i < written; ++i) ::unlink((files[i].first + ".tmp").c_str());
    throw;
  }
  for (const auto& f : files) rename_temporary(f.first);
}

void copy_file_atomically(const std::string& from, const std::string& to) {
  const std::optional<std::string> bytes = read_file(from);
  if (!bytes) throw std::runtime_error(from + ": cannot read it to copy to " + to);
  write_file_atomically(to, *bytes);
}

void append_to_file(const std::string& path, std::string_view bytes) {
  Descriptor d{::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644)};
  if (d.fd < 0) fail(path, "cannot open to append", errno);
  struct stat before {};
  if (::fstat(d.fd, &before) != 0) fail(path, "cannot read its size", errno);
  int err = write_all(d.fd, bytes);
  if (err == 0 && (err = checked_close(d)) == 0) return;
  // Half a line is cut off again: the file ends where it ended before.
  if (d.fd >= 0 && ::ftruncate(d.fd, before.st_size) != 0) err = err ? err : errno;
  fail(path, "cannot append", err);
}

void rename_file(const std::string& from, const std::string& to) {
  if (::rename(from.c_str(), to.c_str()) == 0) return;
  const int err = errno;
  throw WriteError(write_failure(to, "cannot rename " + from + " to it", err), err);
}

void sync_file(const std::string& path) {
  Descriptor d{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (d.fd < 0) fail(path, "cannot open to flush", errno);
  if (::fsync(d.fd) != 0) fail(path, "cannot flush to the device", errno);
  if (const int err = checked_close(d)) fail(path, "cannot close", err);
}

}  // namespace hns
