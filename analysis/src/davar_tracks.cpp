// Coefficient tracks: the weighted fit of every DAVAR window's curve, warm-started from
// the previous window, with the tau-correlation tables cached by window (docs/davar-tracks.md).
#include "gyronoise/analysis/davar_tracks.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <tuple>
#include <utility>

#include "fit_correlation.hpp"
#include "fit_internal.hpp"
#include "gyronoise/core/error.hpp"

namespace gyronoise::analysis {
namespace {

using fit_detail::CorrelationTable;
using fit_detail::Curve;
using fit_detail::SquaredCoefficients;

/// The z = a / se(a) below which a coefficient counts as unresolved (fit.hpp's rule for
/// automatic terms, applied here to listed terms as well: docs/davar-tracks.md).
constexpr double kResolvedZ = 2.0;

/// The tables of one call, keyed by what they depend on: (N, the averaging factors,
/// the terms averaged at each). A surface's windows of one length share one grid, so in
/// practice this is a cache by window length. Bounded in bytes (a table holds 112 M^2
/// bytes); past the bound the least recently used table is dropped.
class TableCache {
 public:
  explicit TableCache(Estimator e) : estimator_(e) {}

  std::shared_ptr<const CorrelationTable> table(const Curve& curve) {
    Key key{curve.n_phase_points, curve.m, fit_detail::terms_averaged(curve)};
    std::lock_guard lock(mutex_);
    ++stats_.lookups;
    ++clock_;
    if (auto it = entries_.find(key); it != entries_.end()) {
      it->second.last_use = clock_;
      return it->second.table;
    }
    // Built under the lock: builds are rare (one per distinct window length) and the
    // counts then stay exact whatever the thread count.
    auto built = std::make_shared<const CorrelationTable>(estimator_, curve.n_phase_points, std::get<1>(key),
                                                          std::get<2>(key));
    ++stats_.built;
    const std::size_t bytes = table_bytes(curve.size());
    while (!entries_.empty() && bytes_ + bytes > kCapacityBytes) evict_oldest();
    bytes_ += bytes;
    entries_.emplace(std::move(key), Entry{built, clock_, bytes});
    return built;
  }

  TrackCacheStats stats() const { return stats_; }

 private:
  using Key = std::tuple<long, std::vector<long>, std::vector<long>>;
  struct Entry {
    std::shared_ptr<const CorrelationTable> table;
    std::size_t last_use = 0;
    std::size_t bytes = 0;
  };
  static constexpr std::size_t kCapacityBytes = std::size_t{64} << 20;
  static std::size_t table_bytes(std::size_t points) { return 112 * points * points + 256; }

  void evict_oldest() {
    auto oldest = std::min_element(entries_.begin(), entries_.end(), [](const auto& a, const auto& b) {
      return a.second.last_use < b.second.last_use;
    });
    bytes_ -= oldest->second.bytes;
    entries_.erase(oldest);
  }

  Estimator estimator_;
  std::mutex mutex_;
  std::map<Key, Entry> entries_;
  std::size_t bytes_ = 0;
  std::size_t clock_ = 0;
  TrackCacheStats stats_;
};

/// The fit's options for every window: the track's terms in place of fit.terms.
FitOptions window_fit_options(const TrackOptions& options) {
  FitOptions f = options.fit;
  f.terms = options.terms;
  return f;
}

/// A term the window does not resolve: fit.hpp's one-sided bound when it has an
/// interval, else (terms not separable) just the flag.
void mark_resolution(TermEstimate& t, double confidence) {
  if (!t.fitted) return;
  if (!t.has_interval) {
    t.resolved = false;
    return;
  }
  if (t.resolved && t.z_score < kResolvedZ) fit_detail::bound_unresolved(t, confidence);
}

TrackPoint track_point(FitResult&& fit) {
  TrackPoint p;
  p.terms = fit.terms;
  for (auto& t : p.terms) mark_resolution(t, fit.confidence);
  p.chi2_per_dof = fit.chi2_per_dof;
  p.p_value = fit.p_value;
  return p;
}

/// The fitted squared coefficients, the next window's warm start.
SquaredCoefficients squared(const FitResult& fit) {
  SquaredCoefficients a{};
  for (auto t : kAllTerms) {
    const TermEstimate& e = fit[t];
    if (e.fitted) a[static_cast<std::size_t>(t)] = e.value * e.value;
  }
  return a;
}

/// The last few window lengths' curves of a chunk, whose memoised EDFs serve the next
/// window of the same length (Curve::share_edfs: the values are the same function of
/// (estimator, N, m); only the time to compute them is saved). A few, because variable
/// windows come back to a handful of lengths.
class RecentCurves {
 public:
  void lend_edfs(Curve& curve) const {
    for (const Curve& c : curves_)
      if (c.n_phase_points == curve.n_phase_points) curve.share_edfs(c);
  }
  void keep(Curve&& curve) {
    for (Curve& c : curves_)
      if (c.n_phase_points == curve.n_phase_points) {
        c = std::move(curve);
        return;
      }
    if (curves_.size() == kKept) curves_.erase(curves_.begin());
    curves_.push_back(std::move(curve));
  }

 private:
  static constexpr std::size_t kKept = 8;
  std::vector<Curve> curves_;
};

/// Fits windows [first, last) in order, the first cold, each next one from its
/// predecessor's solution (a window that failed leaves the next one cold).
void fit_chunk(const DavarSurface& surface, const FitOptions& fit_options, TableCache& cache, std::size_t first,
               std::size_t last, std::vector<TrackPoint>& out) {
  std::optional<SquaredCoefficients> warm;
  RecentCurves recent;
  for (std::size_t k = first; k < last; ++k) {
    try {
      Curve curve = fit_detail::prepared_curve(fit_input(surface.curve(k)), fit_options, std::nullopt);
      if (curve.knows_record()) curve.correlation = cache.table(curve);
      recent.lend_edfs(curve);
      FitResult fit = fit_detail::fit_prepared(curve, fit_options, warm ? &*warm : nullptr);
      warm = squared(fit);
      recent.keep(std::move(curve));
      out[k] = track_point(std::move(fit));
    } catch (const InputError& e) {
      out[k] = TrackPoint{};
      out[k].ok = false;
      out[k].failure = e.what();
      for (auto t : kAllTerms) out[k].terms[static_cast<std::size_t>(t)].term = t;
      warm.reset();
    }
  }
}

void check_surface(const DavarSurface& surface) {
  if (!surface.rate_unit)
    throw InputError("the surface's unit is unknown: the record's rate unit must be given to the DAVAR engine",
                     {.source = "tracks", .key = "unit", .value = std::string(name(surface.estimator))});
  if (surface.rate_unit->dimension != units::Dimension::rate)
    throw InputError("coefficient tracks need a gyro record in rate or angle units, not dimensionless data",
                     {.source = "tracks", .key = "unit", .value = std::string(surface.rate_unit->symbol)});
  if (surface.estimator != Estimator::oadev && surface.estimator != Estimator::adev)
    throw InputError("coefficient tracks fit the five-term Allan model: the surface must be an oadev (or adev) one",
                     {.source = "tracks", .key = "estimator", .value = std::string(name(surface.estimator))});
  GYRONOISE_EXPECTS(surface.first_point.size() == surface.windows.size() + 1);
}

}  // namespace

void TrackOptions::validate() const {
  if (fit.method != FitMethod::ceres && fit.method != FitMethod::nlopt)
    throw InputError("coefficient tracks need a weighted fit (ceres or nlopt): the others give no intervals",
                     {.source = "tracks", .key = "method", .value = std::string(name(fit.method))});
  if (threads < 1 || threads > 256)
    throw InputError("must be in [1, 256]", {.source = "tracks", .key = "threads", .value = std::to_string(threads)});
  window_fit_options(*this).validate();
}

CoefficientTracks coefficient_tracks(const DavarSurface& surface, const TrackOptions& options) {
  options.validate();
  check_surface(surface);
  const FitOptions fit_options = window_fit_options(options);
  CoefficientTracks tracks;
  tracks.terms = fit_detail::requested_terms(fit_options);
  tracks.confidence = options.fit.confidence;
  tracks.points.resize(surface.windows.size());
  TableCache cache(surface.estimator);

  const std::size_t windows = surface.windows.size();
  const std::size_t chunks = (windows + kTrackChunkWindows - 1) / kTrackChunkWindows;
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&] {
    for (std::size_t c = next++; c < chunks; c = next++) {
      try {
        fit_chunk(surface, fit_options, cache, c * kTrackChunkWindows,
                  std::min(windows, (c + 1) * kTrackChunkWindows), tracks.points);
      } catch (...) {  // a defect or bad_alloc: rethrown on the calling thread
        std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = chunks;
      }
    }
  };
  const auto threads = std::min<std::size_t>(static_cast<std::size_t>(options.threads), std::max<std::size_t>(chunks, 1));
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  tracks.cache = cache.stats();
  return tracks;
}

}  // namespace gyronoise::analysis
