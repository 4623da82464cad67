#pragma once
// Progress of long work: count, rate and ETA on a terminal, silent otherwise
// (pipes, CI logs). Wall-clock is used only for this display, never in results.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace hns {

class Progress {
 public:
  // `show`: false keeps it silent (a distributed run's other ranks).
  Progress(std::string label, long total, std::string unit = "ep", bool show = true)
      : label_(std::move(label)), unit_(std::move(unit)), total_(total), enabled_(show && isatty(fileno(stderr)) != 0),
        start_(Clock::now()), last_(start_) {}
  ~Progress() { finish(); }

  void tick(long n = 1) {
    done_ += n;
    const auto now = Clock::now();
    if (!enabled_ || (now - last_ < std::chrono::milliseconds(200) && done_ < total_)) return;
    last_ = now;
    draw(now);
  }
  // A short text shown after the rate (e.g. the running loss).
  void note(std::string text) { note_ = std::move(text); }
  void finish() {
    if (enabled_ && !finished_) {
      draw(Clock::now());
      std::fputc('\n', stderr);
    }
    finished_ = true;
  }

 private:
  using Clock = std::chrono::steady_clock;
  void draw(Clock::time_point now) {
    const double seconds = std::chrono::duration<double>(now - start_).count();
    const double rate = seconds > 0 ? done_ / seconds : 0.0;
    const long eta = rate > 0 ? static_cast<long>((total_ - done_) / rate) : 0;
    std::fprintf(stderr, "\r%s %ld/%ld  %.1f %s/s  ETA %ld:%02ld  %s   ", label_.c_str(), done_, total_, rate,
                 unit_.c_str(), eta / 60, eta % 60, note_.c_str());
    std::fflush(stderr);
  }
  std::string label_, unit_, note_;
  long total_ = 0, done_ = 0;
  bool enabled_ = false, finished_ = false;
  Clock::time_point start_, last_;
};

}  // namespace hns
