#pragma once
// What a command may write, decided before it does any work: an existing output is
// replaced only on --overwrite, an output is never one of the inputs, a folder that
// is not this command's own is never touched, and two processes never write one
// output at once.
#include <stdexcept>
#include <string>
#include <vector>

namespace hns::cli {

// Marks a folder of Grad-CAM overlays, which a later run may write into again.
inline constexpr const char* kGradcamMarker = ".hns-gradcam";

struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// An output file: refused when it is one of the inputs (the same file, through links
// too), or when it exists and neither --overwrite nor --resume was given.
void check_file_output(const std::string& out, const std::vector<std::string>& inputs, bool overwrite,
                       bool resume = false);

// A folder output: refused when it is not empty and holds no `marker` file (a
// folder this command made before), or when it holds one of the inputs.
void check_folder_output(const std::string& dir, const std::string& marker, const std::vector<std::string>& inputs);

// Refuses a list of input files that names one file twice (through links too).
void check_distinct_inputs(const std::vector<std::string>& files, const std::string& what, const std::string& why);

// Holds an exclusive lock on `out` for the life of the command (an flock on
// "<out>.lock", released by the kernel if the process dies); a second writer is
// refused with one line. The lock file is removed on a normal end.
class OutputLock {
 public:
  explicit OutputLock(const std::string& out);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

// Where a dataset command writes. A resumable output (collect, guide) is written
// in place when fresh (finished episodes survive a kill, --resume continues).
// --overwrite of an existing file, and every output that cannot resume (merge,
// eval --save-rollouts), is written as "<out>.partial" and renamed over `out`
// when complete, so an interrupted run leaves no half file and any old file as it
// was; --resume continues a partial.
enum class Resumable { Yes, No };
class DatasetTarget {
 public:
  DatasetTarget(const std::string& out, bool overwrite, bool resume, Resumable resumable = Resumable::Yes);
  ~DatasetTarget();  // a failed command leaves no partial
  DatasetTarget(const DatasetTarget&) = delete;
  DatasetTarget& operator=(const DatasetTarget&) = delete;
  const std::string& path() const { return path_; }
  bool resume() const { return resume_; }
  void commit();

 private:
  std::string out_, path_;
  bool replacing_ = false, resume_ = false, committed_ = false;
};

}  // namespace hns::cli
