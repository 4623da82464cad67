#pragma once
// Runs independent work items on worker threads and hands the results back on
// the calling thread in index order, so output is the same whatever the thread
// count (each item must depend only on its index).
#include <algorithm>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

namespace hns {

inline int resolve_jobs(int jobs) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return jobs > 0 ? jobs : cores;
}

template <class T>
void parallel_ordered(const std::vector<int>& items, int jobs, const std::function<T(int)>& produce,
                      const std::function<void(int, T&)>& consume) {
  jobs = std::max(1, std::min<int>(resolve_jobs(jobs), static_cast<int>(items.size())));
  if (jobs <= 1) {
    for (int item : items) {
      T result = produce(item);
      consume(item, result);
    }
    return;
  }
  std::mutex mutex;
  std::condition_variable changed;
  std::map<size_t, T> finished;
  size_t next_to_start = 0, next_to_consume = 0;
  const size_t window = static_cast<size_t>(jobs) * 4;  // bounds memory held in results
  std::exception_ptr error;

  auto worker = [&] {
    for (;;) {
      size_t slot;
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return error || next_to_start >= items.size() || next_to_start < next_to_consume + window; });
        if (error || next_to_start >= items.size()) return;
        slot = next_to_start++;
      }
      try {
        T result = produce(items[slot]);
        std::lock_guard lock(mutex);
        finished.emplace(slot, std::move(result));
      } catch (...) {
        std::lock_guard lock(mutex);
        error = std::current_exception();
      }
      changed.notify_all();
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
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
      consume(items[next_to_consume], result);
      {
        std::lock_guard lock(mutex);
        ++next_to_consume;
      }
      changed.notify_all();
    }
  } catch (...) {
    std::lock_guard lock(mutex);
    error = std::current_exception();
  }
  changed.notify_all();
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace hns
