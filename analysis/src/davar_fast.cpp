// The fast exact DAVAR engine (docs/davar.md, "The fast engine"): for each averaging
// factor one sweep over the phase accumulates the squared second (oadev) or third (ohdev)
// differences as a double-double running sum, read at every window's first and one-past-
// last term; a window's sum is the difference of its two readings. The readings are
// taken in index order from the windows' starts and ends, each sorted once, so the
// memory beyond the phase is a few arrays of the windows' count.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <exception>
#include <memory>
#include <numeric>
#include <thread>
#include <utility>
#include <unordered_map>

#include "davar_layout.hpp"
#include "edf_cache.hpp"
#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/system_memory.hpp"
#include "window_noise_id.hpp"

namespace gyronoise::analysis {
namespace {

/// An unevaluated sum hi + lo (docs/davar.md, "Why double-double").
struct DoubleDouble {
  double hi = 0.0;
  double lo = 0.0;
};

/// s += v: Knuth's TwoSum gives the exact rounding error of hi + v, gathered in lo.
/// Only hi is on the loop-carried path, so this costs one dependent addition per term.
inline void add(DoubleDouble& s, double v) {
  const double sum = s.hi + v;
  const double v_part = sum - s.hi;
  const double error = (s.hi - (sum - v_part)) + (v - v_part);
  s.hi = sum;
  s.lo += error;
}

/// a - b rounded to a double (TwoSum on the high parts, then the low parts).
inline double difference(const DoubleDouble& a, const DoubleDouble& b) {
  const double d = a.hi - b.hi;
  const double a_part = d - a.hi;
  const double error = (a.hi - (d - a_part)) + (-b.hi - a_part);
  return d + (error + (a.lo - b.lo));
}

/// An uninitialised scratch array on huge pages: aligned to 2 MiB and rounded up to
/// whole huge pages, so that the advice covers all of it. On a virtual machine a 4 KiB
/// page fault costs microseconds, and a surface's scratch is megabytes.
template <class T>
struct HugeArray {
  struct Free {
    void operator()(T* p) const { std::free(p); }
  };
  std::unique_ptr<T[], Free> data;
  explicit HugeArray(std::size_t n) {
    const std::size_t page = system::kHugePageBytes;
    const std::size_t bytes = std::max<std::size_t>(1, (n * sizeof(T) + page - 1) / page) * page;
    data.reset(static_cast<T*>(std::aligned_alloc(page, bytes)));
    if (!data) throw std::bad_alloc();
    system::advise_huge_pages(data.get(), bytes);
  }
  T* get() const { return data.get(); }
};

/// The windows' query indices in ascending order, computed once for every factor: by
/// start, and by start + length (the end of window k's terms is start + L + 1 - span, a
/// shift by the same span for every window, so one order serves every factor).
struct QueryOrder {
  std::vector<std::size_t> by_start;
  std::vector<std::size_t> by_end;
};

/// Window indices in ascending key(k) order, ties by index (so the order is unique).
template <class Key>
std::vector<std::size_t> ascending(std::size_t n, const Key& key) {
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto before = [&](std::size_t a, std::size_t b) { return key(a) < key(b); };
  if (std::is_sorted(order.begin(), order.end(), before)) return order;  // fixed windows
  long lowest = key(0), highest = key(0);
  for (std::size_t k = 1; k < n; ++k) {
    lowest = std::min(lowest, key(k));
    highest = std::max(highest, key(k));
  }
  const auto range = static_cast<std::size_t>(highest - lowest) + 1;
  if (range <= 4 * n + (std::size_t{1} << 16)) {
    // Keys are phase indices, a range of about the record's length: a counting sort,
    // stable, so ties stay in index order (a comparison sort cost 18 % of a surface of
    // variable windows).
    std::vector<std::size_t> first(range + 1, 0);
    for (std::size_t k = 0; k < n; ++k) ++first[static_cast<std::size_t>(key(k) - lowest) + 1];
    for (std::size_t r = 1; r <= range; ++r) first[r] += first[r - 1];
    for (std::size_t k = 0; k < n; ++k) order[first[static_cast<std::size_t>(key(k) - lowest)]++] = k;
    return order;
  }
  // Sort (key, index) pairs: no indirection in the comparisons.
  std::vector<std::pair<long, std::size_t>> keyed(n);
  for (std::size_t k = 0; k < n; ++k) keyed[k] = {key(k), k};
  std::sort(keyed.begin(), keyed.end());
  for (std::size_t k = 0; k < n; ++k) order[k] = keyed[k].second;
  return order;
}

QueryOrder query_order(std::span<const DavarWindow> windows) {
  return {.by_start = ascending(windows.size(), [&](std::size_t k) { return windows[k].start; }),
          .by_end = ascending(windows.size(), [&](std::size_t k) {
            return windows[k].start + windows[k].length;
          })};
}

/// The point classes of one factor m (davar.hpp, DavarPointClass): the EDF depends on
/// (alpha, m, L + 1) only, and an interval is its deviation times factors of the EDF and
/// the confidence (edf.hpp, deviation_interval). Each new class is appended to `classes`.
class ClassCache {
 public:
  /// Lengths in [shortest, longest]: a flat table by (length, alpha) when that range is
  /// small enough (every surface of windows from one record's lengths but the most
  /// scattered), a hash map otherwise.
  ClassCache(Estimator e, long m, const DavarOptions& options, std::vector<DavarPointClass>& classes,
             long shortest, long longest)
      : e_(e), m_(m), options_(options), classes_(classes), shortest_(shortest) {
    const auto range = static_cast<std::size_t>(longest - shortest) + 1;
    if (range <= kFlatLengths) flat_.assign(range * kFlatAlphas, kNone);
  }

  std::uint32_t get(int alpha, long length) {
    const std::int64_t key = static_cast<std::int64_t>(length) * kAlphas + (alpha + 8);
    if (key == last_key_) return last_;
    std::uint32_t* slot = nullptr;
    if (!flat_.empty()) {
      GYRONOISE_EXPECTS(alpha >= kLowestAlpha && alpha < kLowestAlpha + static_cast<int>(kFlatAlphas));
      slot = &flat_[static_cast<std::size_t>(length - shortest_) * kFlatAlphas +
                    static_cast<std::size_t>(alpha - kLowestAlpha)];
    } else {
      slot = &index_.try_emplace(key, kNone).first->second;
    }
    if (*slot == kNone) {
      GYRONOISE_EXPECTS(classes_.size() < kNone);  // fewer classes than points, and points are checked
      const double nu = detail::edf(e_, alpha, m_, length + 1, options_.edf_model, lag_sums_);
      const Interval unit = deviation_interval(1.0, nu, options_.confidence);
      classes_.push_back({.alpha = alpha, .edf = nu, .low = unit.low, .high = unit.high});
      *slot = static_cast<std::uint32_t>(classes_.size() - 1);  // only once the class exists
    }
    last_key_ = key;
    return last_ = *slot;
  }

 private:
  static constexpr std::size_t kAlphas = 16;  // alpha + 8 in [0, 16): the hash key
  // oadev and ohdev measure alpha in [-4, 2]: 8 slots per length keep the table small
  // (64 KB per factor for 2,001 lengths), where random lengths read it at random.
  static constexpr int kLowestAlpha = -4;
  static constexpr std::size_t kFlatAlphas = 8;
  static constexpr std::size_t kFlatLengths = std::size_t{1} << 16;
  static constexpr std::uint32_t kNone = 0xffffffffu;
  Estimator e_;
  long m_;
  const DavarOptions& options_;
  std::vector<DavarPointClass>& classes_;
  long shortest_;
  std::vector<std::uint32_t> flat_;
  std::unordered_map<std::int64_t, std::uint32_t> index_;
  detail::EdfLagCache lag_sums_;  // Greenhall's kernel sums, shared by every length
  std::int64_t last_key_ = -1;
  std::uint32_t last_ = 0;
};

/// Everything one factor's sweep reads; the points it writes are its own.
struct SweepInput {
  std::span<const double> phase;
  double tau0;
  std::span<const DavarWindow> windows;
  const detail::DavarLayout& layout;
  const QueryOrder& order;
  std::span<const int> alphas;  ///< per point; empty for a fixed alpha (options.noise.alpha)
  const DavarOptions& options;
};

/// The squared difference of order 2 or 3 at lag m starting at x[i], as estimators.cpp
/// computes it (same operations in the same order, so the same term values).
template <int Order>
inline double squared_difference(const double* x, long m, long i) {
  double d;
  if constexpr (Order == 2)
    d = x[i + 2 * m] - 2.0 * x[i + m] + x[i];
  else
    d = x[i + 3 * m] - 3.0 * x[i + 2 * m] + 3.0 * x[i + m] - x[i];
  return d * d;
}

void throw_not_finite() {
  throw InputError(
      "the phase data contain a non-finite value (NaN or infinity) or overflow; "
      "every sample must be a finite number",
      {.key = "phase data"});
}

/// Terms summed between two rounds of window queries: the running sum after each term
/// of a block is kept (kSweepBlock + 1 double-doubles, 32 KiB, in cache), then every
/// window whose start or end falls in the block reads it there, so the summing loop
/// runs without a branch per query.
constexpr long kSweepBlock = 2048;

/// One sweep at factor index j: the deviation of every window whose grid has ms[j], into
/// deviations[k]. The running sum P(i) (terms [0, i)) is read at each window's first term
/// (kept in at_start) and at its end, where the window's sum is the difference of the two
/// readings. A window's end comes after its start (n = L + 1 - span >= 1), so within a
/// block the starts are read first. The term count and the divisor are those of
/// estimators.cpp's finish(): sum / (c tau^2 n) (term_count: oadev N - 2m, ohdev N - 3m on
/// N = L + 1 phase points).
template <int Order>
void sweep(const SweepInput& in, std::size_t j, DoubleDouble* at_start, DoubleDouble* block,
           std::span<double> deviations) {
  const long m = in.layout.ms[j];
  const long span = Order * m;
  const double tau = static_cast<double>(m) * in.tau0;
  const double scale = (Order == 2 ? 2.0 : 6.0) * tau * tau;
  const auto has = [&](std::size_t k) {
    return in.layout.first_point[k + 1] - in.layout.first_point[k] > j;
  };
  const std::size_t w = in.windows.size();
  const double* x = in.phase.data();
  const long n_terms_record = static_cast<long>(in.phase.size()) - span;
  DoubleDouble acc;  // P(i)
  std::size_t a = 0, b = 0;
  for (long begin = 0; b < w; begin += kSweepBlock) {
    GYRONOISE_EXPECTS(begin <= n_terms_record);  // every window lies in the phase
    const long last = std::min(begin + kSweepBlock, n_terms_record);  // block holds P(begin..last)
    block[0] = acc;
    for (long i = begin; i < last; ++i) {
      add(acc, squared_difference<Order>(x, m, i));
      block[i - begin + 1] = acc;
    }
    for (; a < w; ++a) {
      const std::size_t k = in.order.by_start[a];
      if (!has(k)) continue;
      if (in.windows[k].start > last) break;
      at_start[k] = block[in.windows[k].start - begin];
    }
    for (; b < w; ++b) {
      const std::size_t k = in.order.by_end[b];
      if (!has(k)) continue;
      const long n_terms = in.windows[k].length + 1 - span;
      const long q = in.windows[k].start + n_terms;
      if (q > last) break;
      // A sum of squares: >= 0 but for rounding; NaN (a non-finite phase) is refused
      // before the clamp, which would turn it into 0.
      const double sum = difference(block[q - begin], at_start[k]);
      const double variance = sum / (scale * static_cast<double>(n_terms));
      if (!std::isfinite(variance)) throw_not_finite();
      deviations[k] = std::sqrt(std::max(0.0, variance));
    }
  }
}

/// Every factor's deviations, factor j at out[j W .. (j + 1) W), the factors spread over
/// the threads (factor j on thread j mod T): each value is computed by the same
/// operations whatever T, so the surface is bit-identical for every thread count.
void all_deviations(const SweepInput& in, int threads, std::span<double> out) {
  const std::size_t n_factors = in.layout.ms.size();
  const std::size_t w = in.windows.size();
  GYRONOISE_EXPECTS(out.size() == n_factors * w);
  const std::size_t n_threads =
      std::min<std::size_t>(static_cast<std::size_t>(threads), std::max<std::size_t>(n_factors, 1));
  std::vector<std::exception_ptr> errors(n_factors);
  const auto work = [&](std::size_t t) {
    std::size_t j = t;
    try {  // nothing may escape a thread: the error is kept for its factor
      HugeArray<DoubleDouble> at_start(w);  // each read only after its window's start wrote it
      std::vector<DoubleDouble> block(static_cast<std::size_t>(kSweepBlock) + 1);
      const bool hadamard = traits(in.options.estimator).difference.order == 3;
      for (; j < n_factors; j += n_threads) {
        const std::span<double> row = out.subspan(j * w, w);
        if (hadamard)
          sweep<3>(in, j, at_start.get(), block.data(), row);
        else
          sweep<2>(in, j, at_start.get(), block.data(), row);
      }
    } catch (...) {
      errors[j] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < n_threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
  for (const auto& err : errors)  // the first failing factor's error, whatever the threads
    if (err) std::rethrow_exception(err);
}

/// Each point's class (factor by factor, as the deviations; the holes past a window's
/// grid 0 in both arrays): its noise type, from
/// `alphas` (the surface's long form) or the options' fixed alpha, with its window's
/// length and its factor.
void assign_classes(const SweepInput& in, DavarSurface& surface) {
  const std::size_t w = in.windows.size();
  const auto [shortest, longest] = std::minmax_element(
      in.windows.begin(), in.windows.end(), [](const DavarWindow& a, const DavarWindow& b) { return a.length < b.length; });
  for (std::size_t j = 0; j < in.layout.ms.size(); ++j) {
    ClassCache cache(in.options.estimator, in.layout.ms[j], in.options, surface.classes, shortest->length,
                     longest->length);
    std::uint32_t* row = surface.point_class.data() + j * w;
    for (std::size_t k = 0; k < w; ++k) {
      const std::size_t first = in.layout.first_point[k];
      if (first + j >= in.layout.first_point[k + 1]) {  // a hole: deviation 0, class 0
        surface.deviations[j * w + k] = 0.0;
        row[k] = 0;
        continue;
      }
      const int alpha = in.alphas.empty() ? in.options.noise.alpha : in.alphas[first + j];
      row[k] = cache.get(alpha, in.windows[k].length);
    }
  }
  if (surface.classes.empty()) surface.classes.push_back({});
}

std::vector<int> surface_alphas(std::span<const double> phase, std::span<const DavarWindow> windows,
                                const detail::DavarLayout& layout, const DavarOptions& options) {
  if (options.noise.mode == NoiseIdPolicy::Mode::fixed) return {};  // read from the options
  return detail::window_alphas(phase, windows, layout.ms, layout.first_point, options.estimator,
                               options.noise, options.threads);
}

}  // namespace

DavarSurface davar(std::span<const double> phase, double tau0, const units::Unit& rate_unit,
                   std::span<const DavarWindow> windows, const DavarOptions& options) {
  const detail::DavarLayout layout = detail::davar_layout(phase, tau0, windows, options);
  DavarSurface surface = detail::empty_surface(tau0, rate_unit, windows, options, layout);
  if (windows.empty()) return surface;
  const std::vector<int> alphas = surface_alphas(phase, windows, layout, options);
  const QueryOrder order = query_order(windows);
  const SweepInput in{phase, tau0, windows, layout, order, alphas, options};
  all_deviations(in, options.threads, surface.deviations);
  assign_classes(in, surface);
  return surface;
}

}  // namespace gyronoise::analysis
