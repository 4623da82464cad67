#include "outputs.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>

#include "hns/util/files.hpp"

namespace fs = std::filesystem;

namespace hns::cli {

namespace {

// True when both paths name one existing file, or would name one file.
bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
  return fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec);
}

void refuse_inputs(const std::string& out, const std::vector<std::string>& inputs) {
  for (const auto& in : inputs)
    if (!in.empty() && same_file(out, in)) throw OutputError(out + ": is also an input (" + in + "); choose another output");
}

}  // namespace

void check_file_output(const std::string& out, const std::vector<std::string>& inputs, bool overwrite, bool resume) {
  if (out.empty()) throw OutputError("the output path is empty");
  refuse_inputs(out, inputs);
  std::error_code ec;
  if (fs::is_directory(out, ec)) throw OutputError(out + ": is a folder, expected a file path");
  if (fs::exists(out, ec) && !overwrite && !resume)
    throw OutputError(out + ": already exists; give --overwrite to replace it" +
                      std::string(resume ? "" : " (or --resume where the command has it)"));
}

void check_distinct_inputs(const std::vector<std::string>& files, const std::string& what, const std::string& why) {
  for (size_t i = 0; i < files.size(); ++i)
    for (size_t j = i + 1; j < files.size(); ++j)
      if (same_file(files[i], files[j]))
        throw OutputError(what + ": " + files[i] + " and " + files[j] +
                          " are the same file (" + why + ")");
}

void check_folder_output(const std::string& dir, const std::string& marker, const std::vector<std::string>& inputs) {
  if (dir.empty()) throw OutputError("the output folder is empty");
  refuse_inputs(dir, inputs);
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  if (!fs::is_directory(dir, ec)) throw OutputError(dir + ": exists and is not a folder");
  // An input inside the folder would be lost with the folder's old frames.
  for (const auto& in : inputs) {
    const auto parent = fs::weakly_canonical(fs::absolute(in), ec).parent_path();
    if (parent == fs::weakly_canonical(fs::absolute(dir), ec))
      throw OutputError(dir + ": holds the input " + in + "; choose another folder");
  }
  if (fs::is_empty(dir, ec) || fs::exists(fs::path(dir) / marker, ec)) return;
  throw OutputError(dir + ": is not empty and was not made by this command; choose a new or empty folder");
}

OutputLock::OutputLock(const std::string& out) : path_(out + ".lock") {
  // The holder removes the lock file when it ends: a lock taken on a file that was
  // just removed is retried on the new one, so two writers never both hold it.
  for (int attempt = 0; attempt < 8; ++attempt) {
    fd_ = ::open(path_.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      const int err = errno;
      throw OutputError(write_failure(out, "cannot create the lock file " + path_, err));
    }
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      fd_ = -1;
      throw OutputError(out + ": another hns process is writing it (" + path_ + " is locked)");
    }
    struct stat held {}, named {};
    if (::fstat(fd_, &held) == 0 && ::stat(path_.c_str(), &named) == 0 && held.st_ino == named.st_ino &&
        held.st_dev == named.st_dev)
      return;
    ::close(fd_);
    fd_ = -1;
  }
  throw OutputError(out + ": cannot lock " + path_);
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());
  ::close(fd_);
}

DatasetTarget::DatasetTarget(const std::string& out, bool overwrite, bool resume, Resumable resumable)
    : out_(out), path_(out) {
  if (overwrite && resume) throw OutputError(out + ": give --overwrite or --resume, not both");
  const std::string partial = out + ".partial";
  if (resume && fs::exists(partial)) {
    path_ = partial;
    replacing_ = true;
  } else if (resumable == Resumable::No || (overwrite && fs::exists(out))) {
    fs::remove(partial);
    path_ = partial;
    replacing_ = true;
  }
  resume_ = resume;
}

DatasetTarget::~DatasetTarget() {
  std::error_code ec;
  if (replacing_ && !committed_) fs::remove(path_, ec);
}

void DatasetTarget::commit() {
  if (replacing_) rename_file(path_, out_);
  committed_ = true;
}

}  // namespace hns::cli
