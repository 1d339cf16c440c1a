#pragma once
// A minimal deterministic parallel loop: [0, count) is cut into pieces of a fixed size
// that idle workers take in turn (the first worker runs on the caller's thread).
// Callers make every index's result independent of which piece or worker runs it, so
// the output does not depend on the thread count. Pieces rather than one range per
// worker: on a shared machine a worker whose core is busy elsewhere takes fewer
// pieces instead of holding the whole pass up (with one range per worker a pass lasts
// as long as its slowest worker). Exceptions from any piece are
// rethrown (the first one); the other workers stop taking pieces.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace gyronoise::simulator::detail {

/// The number of ranges parallel_ranges() uses for `count` items and `threads` threads.
inline std::size_t worker_count(std::size_t count, int threads) {
  return std::max<std::size_t>(1, std::min<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)), count));
}

/// Pieces per worker: small enough to even out a busy core, large enough that taking
/// one (an atomic increment) costs nothing against its work.
inline constexpr std::size_t kPiecesPerWorker = 16;

/// body(begin, end, worker) for a partition of [0, count) into pieces, each run once;
/// worker in [0, worker_count(count, threads)) identifies the thread running it (for
/// per-worker scratch such as FFT plans).
template <class Body>
void parallel_ranges(std::size_t count, int threads, const Body& body) {
  const std::size_t workers = worker_count(count, threads);
  if (workers <= 1) {
    if (count > 0) body(std::size_t{0}, count, std::size_t{0});
    return;
  }
  const std::size_t piece = std::max<std::size_t>(1, count / (workers * kPiecesPerWorker));
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::vector<std::exception_ptr> errors(workers);
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  auto run = [&](std::size_t w) {
    try {
      while (!failed.load(std::memory_order_relaxed)) {
        const std::size_t begin = next.fetch_add(piece, std::memory_order_relaxed);
        if (begin >= count) break;
        body(begin, std::min(count, begin + piece), w);
      }
    } catch (...) {
      errors[w] = std::current_exception();
      failed.store(true, std::memory_order_relaxed);
    }
  };
  for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(run, w);
  run(0);
  for (auto& t : pool) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace gyronoise::simulator::detail
