#pragma once
// A training run's folder, as hns train writes it (only rank 0 of a distributed run).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>

#include "hns/util/files.hpp"

namespace hns {

// Run folder: config, overrides, metrics.csv, log, stages/<name>/{best,last}.pt.
// Only the writer (rank 0 of a distributed run) writes it.
class RunFolder {
 public:
  RunFolder(std::string root, bool writer) : root_(std::move(root)), writer_(writer) {}
  bool writer() const { return writer_; }
  std::string stage_dir(const std::string& stage) const { return root_ + "/stages/" + stage; }
  std::string path(const std::string& name) const { return root_ + "/" + name; }
  // Off a terminal only `always` lines (one per epoch) reach stderr: logs of batch
  // jobs stay short, and the run folder's log.txt has every line.
  void log(const std::string& line, bool always = false) const {
    if (!writer_) return;
    append_to_file(path("log.txt"), line + "\n");
    if (isatty(fileno(stderr)))
      std::cerr << "\r\033[K" << line << "\n";  // over a progress line
    else if (always)
      std::cerr << line << "\n";
  }
  void metric(const std::string& stage, int epoch, double train, double val, double rate) const {
    append_row("metrics.csv", "stage,epoch,train_loss,val_loss,samples_per_s", stage, epoch, train, val, rate);
  }
  void distributed_metric(const std::string& stage, int epoch, int world, double rate, double comm_per_step) const {
    append_row("distributed.csv", "stage,epoch,world_size,samples_per_s,comm_s_per_step", stage, epoch, world, rate,
               comm_per_step);
  }

 private:
  // One CSV row, the header first when the file is new.
  template <class... Values>
  void append_row(const std::string& name, const char* header, const std::string& stage,
                  const Values&... values) const {
    if (!writer_) return;
    std::ostringstream row;
    if (!std::filesystem::exists(path(name))) row << header << "\n";
    row << stage;
    ((row << "," << values), ...);
    row << "\n";
    append_to_file(path(name), row.str());
  }

  std::string root_;
  bool writer_ = true;
};

}  // namespace hns
