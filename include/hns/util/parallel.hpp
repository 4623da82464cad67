#pragma once
// Runs independent work items on worker threads and hands the results back on
// the calling thread in index order, so output is the same whatever the thread
// count (each item must depend only on its index).
#include <algorithm>
#include <condition_variable>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace hns {

inline int resolve_jobs(int jobs) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return jobs > 0 ? jobs : cores;
}

// How parallel_ordered_with runs: `background` keeps the work on worker threads even
// for one job (the caller's own work then overlaps it); `ahead` bounds the results
// held beyond the one consumed next (0: 4 per job).
struct OrderedRun {
  bool background = false;
  size_t ahead = 0;
};

// The general form: each worker makes its own `State` once (`make_state`, on its
// thread: a GL context must live there) and produces items with it; `consume`
// returns false to stop early, which ends the workers.
template <class State, class T>
void parallel_ordered_with(const std::vector<int>& items, int jobs, OrderedRun run,
                           const std::function<std::unique_ptr<State>()>& make_state,
                           const std::function<T(State&, int)>& produce, const std::function<bool(int, T&)>& consume) {
  jobs = std::max(1, std::min<int>(resolve_jobs(jobs), static_cast<int>(items.size())));
  if (jobs <= 1 && !run.background) {
    if (items.empty()) return;
    const std::unique_ptr<State> state = make_state();
    for (int item : items) {
      T result = produce(*state, item);
      if (!consume(item, result)) return;
    }
    return;
  }
  std::mutex mutex;
  std::condition_variable changed;
  std::map<size_t, T> finished;
  size_t next_to_start = 0, next_to_consume = 0;
  const size_t window = run.ahead > 0 ? run.ahead : static_cast<size_t>(jobs) * 4;  // bounds memory held in results
  bool stop = false;
  std::exception_ptr error;

  auto worker = [&] {
    try {
      const std::unique_ptr<State> state = make_state();
      for (;;) {
        size_t slot;
        {
          std::unique_lock lock(mutex);
          changed.wait(lock, [&] {
            return stop || error || next_to_start >= items.size() || next_to_start < next_to_consume + window;
          });
          if (stop || error || next_to_start >= items.size()) return;
          slot = next_to_start++;
        }
        T result = produce(*state, items[slot]);
        std::lock_guard lock(mutex);
        finished.emplace(slot, std::move(result));
        changed.notify_all();
      }
    } catch (...) {
      std::lock_guard lock(mutex);
      if (!error) error = std::current_exception();
      changed.notify_all();
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < jobs && j < static_cast<int>(items.size()); ++j) threads.emplace_back(worker);
  try {
    while (next_to_consume < items.size()) {
      T result;
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return error || finished.count(next_to_consume); });
        if (error) break;
        result = std::move(finished.at(next_to_consume));
        finished.erase(next_to_consume);
      }
      const bool more = consume(items[next_to_consume], result);
      {
        std::lock_guard lock(mutex);
        ++next_to_consume;
        stop = !more;
      }
      changed.notify_all();
      if (!more) break;
    }
  } catch (...) {
    std::lock_guard lock(mutex);
    if (!error) error = std::current_exception();
  }
  {
    std::lock_guard lock(mutex);
    stop = true;
  }
  changed.notify_all();
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

// Items without per-worker state, every result consumed.
template <class T>
void parallel_ordered(const std::vector<int>& items, int jobs, const std::function<T(int)>& produce,
                      const std::function<void(int, T&)>& consume) {
  struct NoState {};
  parallel_ordered_with<NoState, T>(
      items, jobs, {}, [] { return std::make_unique<NoState>(); }, [&](NoState&, int item) { return produce(item); },
      [&](int item, T& result) {
        consume(item, result);
        return true;
      });
}

}  // namespace hns
