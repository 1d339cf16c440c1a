#pragma once
// The one way a study runs its trials on worker threads (monte_carlo.cpp, dynamic_study.cpp):
// each trial writes only its own slot, so the records are the same whatever the thread
// count and the scheduling; the first failure stops the others, and the lowest-numbered
// failing trial's exception is rethrown.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace gyronoise::validation::detail {

/// Runs run_trial(t) for t in [0, trials) on min(threads, trials) workers (the calling
/// thread is one of them) and returns the records in trial order. progress(done, total),
/// when set, is called under a lock after each trial.
template <class Record, class RunTrial>
std::vector<Record> run_trials_in_slots(long trials, int threads, RunTrial&& run_trial,
                                        const std::function<void(long, long)>& progress) {
  std::vector<Record> records(static_cast<std::size_t>(trials));
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(trials));
  std::atomic<long> next{0};
  std::atomic<bool> stop{false};
  std::mutex progress_mutex;
  long done = 0;
  auto worker = [&] {
    for (;;) {
      const long t = next.fetch_add(1);
      if (t >= trials || stop.load()) return;
      const auto slot = static_cast<std::size_t>(t);
      try {
        records[slot] = run_trial(t);
        if (progress) {
          const std::lock_guard lock(progress_mutex);
          progress(++done, trials);
        }
      } catch (...) {
        errors[slot] = std::current_exception();
        stop.store(true);
      }
    }
  };
  const int workers = static_cast<int>(std::min<long>(threads, trials));
  {
    std::vector<std::jthread> pool;
    for (int i = 1; i < workers; ++i) pool.emplace_back(worker);
    worker();
  }  // jthreads join here
  for (const auto& error : errors)  // the lowest-numbered failing trial's error
    if (error) std::rethrow_exception(error);
  return records;
}

}  // namespace gyronoise::validation::detail
