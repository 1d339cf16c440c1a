// The Allan-family estimators (NIST SP 1065 section 5; formulas in estimators.hpp).
#include "gyronoise/analysis/estimators.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <string>

#include "chunked_sum.hpp"
#include "est_simd.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "mvar_batch.hpp"

namespace gyronoise::analysis {

namespace {

using detail::kSumChunk;

// Orders, modification and overlap: NIST SP 1065 section 5 (formulas in estimators.hpp);
// stop divisors: Stable32's tables (max_averaging_factor); alpha ranges: AVAR converges
// for alpha > -3, HVAR for alpha > -5 (NIST SP 1065 section 5.2.6).
constexpr FiniteDifference kAllanSampled{.order = 2, .modified = false, .overlapping = false};
constexpr FiniteDifference kAllanOverlapped{.order = 2, .modified = false, .overlapping = true};
constexpr FiniteDifference kAllanModified{.order = 2, .modified = true, .overlapping = true};
constexpr FiniteDifference kHadamardSampled{.order = 3, .modified = false, .overlapping = false};
constexpr FiniteDifference kHadamardOverlapped{.order = 3, .modified = false, .overlapping = true};

constexpr std::array<EstimatorTraits, 7> kInfo{{
    {Estimator::adev, "adev", "Allan deviation (non-overlapping)", kAllanSampled, 5, -2, 2,
     EdfFamily::greenhall, false},
    {Estimator::oadev, "oadev", "overlapping Allan deviation", kAllanOverlapped, 4, -2, 2,
     EdfFamily::greenhall, false},
    {Estimator::mdev, "mdev", "modified Allan deviation", kAllanModified, 4, -2, 2,
     EdfFamily::greenhall, false},
    {Estimator::tdev, "tdev", "time deviation", kAllanModified, 4, -2, 2, EdfFamily::greenhall,
     true},
    {Estimator::hdev, "hdev", "Hadamard deviation (non-overlapping)", kHadamardSampled, 5, -4, 2,
     EdfFamily::greenhall, false},
    {Estimator::ohdev, "ohdev", "overlapping Hadamard deviation", kHadamardOverlapped, 4, -4, 2,
     EdfFamily::greenhall, false},
    {Estimator::totdev, "totdev", "total deviation", kAllanOverlapped, 2, -2, 2, EdfFamily::total,
     false},
}};

constexpr bool indexed_by_estimator() {
  for (std::size_t i = 0; i < kInfo.size(); ++i)
    if (static_cast<std::size_t>(kInfo[i].estimator) != i) return false;
  return true;
}
static_assert(indexed_by_estimator(), "kInfo lists the estimators in the enum's order");

const EstimatorTraits& info(Estimator e) {
  const auto i = static_cast<std::size_t>(e);
  GYRONOISE_EXPECTS(i < kInfo.size() && "unknown Estimator value");
  return kInfo[i];
}

std::string choices() {
  std::string out;
  for (const auto& i : kInfo) out += (out.empty() ? "" : ", ") + std::string(i.name);
  return out;
}

/// Number of points of x decimated by m (x[0], x[m], x[2m], ...).
long decimated_points(long n, long m) { return n >= 1 ? (n - 1) / m + 1 : 0; }

void check_arguments(Estimator e, std::span<const double> x, double tau0, long m) {
  GYRONOISE_EXPECTS(tau0 > 0.0 && std::isfinite(tau0));
  GYRONOISE_EXPECTS(m >= 1);
  GYRONOISE_EXPECTS(term_count(e, static_cast<long>(x.size()), m) >= 1);
}

/// Turns a sum of squared k-th differences into the variance sum / (divisor tau^2 n).
VarianceEstimate finish(double sum, double divisor, double tau, long n_terms) {
  const double variance = sum / (divisor * tau * tau * static_cast<double>(n_terms));
  if (!std::isfinite(variance))
    throw InputError(
        "the phase data contain a non-finite value (NaN or infinity) or overflow; "
        "every sample must be a finite number",
        {.key = "phase data"});
  return {variance, n_terms};
}

// ---- term kernels: t(i) for the i-th term; the sums of t(i)^2 are chunked ----

double second_difference(const double* x, long m, long i) {
  return x[i + 2 * m] - 2.0 * x[i + m] + x[i];
}

double third_difference(const double* x, long m, long i) {
  return x[i + 3 * m] - 3.0 * x[i + 2 * m] + 3.0 * x[i + m] - x[i];
}

/// Sums of squared overlapping second / third differences at lag m over terms
/// [begin, end): the kernels of oavar and ohvar, the hot loops of an analysis.
GYRONOISE_SIMD_CLONES
double second_difference_squares(const double* x, long m, long begin, long end) {
  return detail::lane_sum_squares(begin, end,
                                  [x, m](long i) { return second_difference(x, m, i); });
}

GYRONOISE_SIMD_CLONES
double third_difference_squares(const double* x, long m, long begin, long end) {
  return detail::lane_sum_squares(begin, end,
                                  [x, m](long i) { return third_difference(x, m, i); });
}

double overlapping_chunk(const double* x, long m, int order, long begin, long end) {
  return order == 2 ? second_difference_squares(x, m, begin, end)
                    : third_difference_squares(x, m, begin, end);
}

/// Sum over terms [0, n_terms) of the overlapping kernel, in fixed chunks.
double overlapping_sum(const double* x, long m, int order, long n_terms, int threads) {
  const long n_chunks = detail::chunk_count(n_terms);
  std::vector<double> sums(static_cast<std::size_t>(n_chunks));
  detail::for_each_chunk(n_chunks, threads, [&](long c) {
    const long begin = c * kSumChunk;
    sums[static_cast<std::size_t>(c)] =
        overlapping_chunk(x, m, order, begin, std::min(begin + kSumChunk, n_terms));
  });
  return detail::ordered_total(sums.data(), n_chunks);
}

/// Octave chain: the second-difference sums of lags m, 2m, 4m, 8m over the same terms
/// [begin, end), sharing the loads (6 per term instead of 12: x[i], x[i+m], ...,
/// x[i+16m]). Each lag's lanes see exactly the operations of second_difference_squares
/// in the same order, so out[g] equals second_difference_squares(x, m << g, ...) bit
/// for bit.
constexpr int kChain = 4;

GYRONOISE_SIMD_CLONES
void second_difference_squares_chain(const double* x, long m, long begin, long end,
                                     double* out) {
  std::array<detail::Lanes, kChain> acc{};
  const auto add = [&](std::size_t lane, long i) {
    double v[kChain + 2];
    v[0] = x[i];
    for (int g = 0; g <= kChain; ++g) v[g + 1] = x[i + (m << g)];
    for (int g = 0; g < kChain; ++g) {
      const double d = v[g + 2] - 2.0 * v[g + 1] + v[0];  // second_difference(x, m << g, i)
      acc[static_cast<std::size_t>(g)][lane] += d * d;
    }
  };
  long i = begin;
  for (; i + detail::kLanes <= end; i += detail::kLanes)
    for (int l = 0; l < detail::kLanes; ++l) add(static_cast<std::size_t>(l), i + l);
  for (std::size_t l = 0; i < end; ++i, ++l) add(l, i);
  for (int g = 0; g < kChain; ++g) out[g] = detail::combine(acc[static_cast<std::size_t>(g)]);
}

/// Lags of a batch in evaluation groups: runs of kChain lags doubling each time (an
/// octave grid) form a chain, every other lag is on its own.
struct LagGroup {
  std::vector<std::size_t> lags;  ///< indices into the batch, ascending m
  bool chain = false;
};

std::vector<LagGroup> group_lags(std::span<const long> ms, int order) {
  std::vector<std::size_t> by_m(ms.size());
  for (std::size_t k = 0; k < by_m.size(); ++k) by_m[k] = k;
  std::stable_sort(by_m.begin(), by_m.end(),
                   [&](std::size_t a, std::size_t b) { return ms[a] < ms[b]; });
  std::vector<LagGroup> groups;
  for (std::size_t k = 0; k < by_m.size();) {
    std::size_t run = 1;
    while (order == 2 && run < kChain && k + run < by_m.size() &&
           ms[by_m[k + run]] == 2 * ms[by_m[k + run - 1]])
      ++run;
    LagGroup g;
    g.chain = run == kChain;
    if (!g.chain) run = 1;
    g.lags.assign(by_m.begin() + static_cast<long>(k), by_m.begin() + static_cast<long>(k + run));
    groups.push_back(std::move(g));
    k += run;
  }
  return groups;
}

/// Many lags in one pass: chunk c of every lag is computed while that part of x is in
/// cache. Chunk sums are stored per (chunk, lag) and added in chunk order; every chunk
/// sum is the one overlapping_sum computes, whichever kernel (single or chain) and
/// thread produced it, so each total equals overlapping_sum(x, m, ...) bit for bit.
std::vector<double> overlapping_sums_blocked(const double* x, std::span<const long> ms,
                                             int order, std::span<const long> n_terms,
                                             int threads) {
  const std::size_t lags = ms.size();
  const long longest = *std::max_element(n_terms.begin(), n_terms.end());
  const long n_chunks = detail::chunk_count(longest);
  const auto groups = group_lags(ms, order);
  std::vector<double> sums(static_cast<std::size_t>(n_chunks) * lags, 0.0);
  detail::for_each_chunk(n_chunks, threads, [&](long c) {
    const long begin = c * kSumChunk;
    double* row = sums.data() + static_cast<std::size_t>(c) * lags;
    for (const auto& g : groups) {
      // A chain needs the whole chunk inside the range of its longest lag (the last).
      if (g.chain && begin + kSumChunk <= n_terms[g.lags.back()]) {
        double out[kChain];
        second_difference_squares_chain(x, ms[g.lags.front()], begin, begin + kSumChunk, out);
        for (int j = 0; j < kChain; ++j) row[g.lags[static_cast<std::size_t>(j)]] = out[j];
        continue;
      }
      for (const std::size_t k : g.lags)
        if (begin < n_terms[k])
          row[k] = overlapping_chunk(x, ms[k], order, begin, std::min(begin + kSumChunk, n_terms[k]));
    }
  });
  std::vector<double> totals(lags, 0.0);
  for (std::size_t k = 0; k < lags; ++k) {
    const long used = detail::chunk_count(n_terms[k]);
    for (long c = 0; c < used; ++c) totals[k] += sums[static_cast<std::size_t>(c) * lags + k];
  }
  return totals;
}

/// MVAR: sum over j in [begin, end) of s_j^2, s_j = sum_{i=j}^{j+m-1} d2(i). s is
/// started directly at `begin` (an 8-lane sum of m second differences) and then moved
/// by s_{j+1} = s_j + d3(j), since d2(j+m) - d2(j) is the third difference at j: O(1)
/// per term, no extra array. (The pass is memory-bound for large m: four streams.)
double modified_segment(const double* x, long m, long begin, long end) {
  detail::Lanes start{};
  long i = begin;
  for (; i + detail::kLanes <= begin + m; i += detail::kLanes)
    for (int l = 0; l < detail::kLanes; ++l)
      start[static_cast<std::size_t>(l)] += second_difference(x, m, i + l);
  for (std::size_t l = 0; i < begin + m; ++i, ++l) start[l] += second_difference(x, m, i);
  double s = detail::combine(start);

  detail::Lanes acc{};
  std::size_t lane = 0;
  for (long j = begin; j < end; ++j) {
    acc[lane] += s * s;
    lane = lane + 1 == detail::kLanes ? 0 : lane + 1;
    if (j + 1 < end) s += third_difference(x, m, j);
  }
  return detail::combine(acc);
}

/// modified_segment(x[k], m, 0, end) for K stretches at once: each stretch's operations
/// are modified_segment's, in its order (the 8-lane start over the first m second
/// differences, then each term's square into lane j % 8 and the move of s by the third
/// difference), so each sum is the same bit for bit; the K chains of s are independent,
/// so their latencies overlap (mvar_batch.hpp).
template <int K>
void modified_segments_interleaved(const double* const* x, long m, long end, double* out) {
  std::array<detail::Lanes, K> start{};
  long i = 0;
  for (; i + detail::kLanes <= m; i += detail::kLanes)
    for (int k = 0; k < K; ++k)
      for (int l = 0; l < detail::kLanes; ++l)
        start[static_cast<std::size_t>(k)][static_cast<std::size_t>(l)] += second_difference(x[k], m, i + l);
  for (int k = 0; k < K; ++k)
    for (long j = i, l = 0; j < m; ++j, ++l)
      start[static_cast<std::size_t>(k)][static_cast<std::size_t>(l)] += second_difference(x[k], m, j);
  std::array<double, K> s{};
  for (int k = 0; k < K; ++k) s[static_cast<std::size_t>(k)] = detail::combine(start[static_cast<std::size_t>(k)]);
  std::array<detail::Lanes, K> acc{};
  std::size_t lane = 0;
  for (long j = 0; j < end; ++j) {
    const bool moves = j + 1 < end;
    for (int k = 0; k < K; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      acc[kk][lane] += s[kk] * s[kk];
      if (moves) s[kk] += third_difference(x[k], m, j);
    }
    lane = lane + 1 == detail::kLanes ? 0 : lane + 1;
  }
  for (int k = 0; k < K; ++k) out[k] = detail::combine(acc[static_cast<std::size_t>(k)]);
}

/// modified_segments_interleaved<4> for stretches that start at consecutive points of one
/// array (x, x + 1, x + 2, x + 3: neighbouring DAVAR windows): the four values each
/// operation needs lie side by side, so the four chains run in the lanes of one vector
/// (the roundings of each lane are the scalar ones: same sums bit for bit). The terms
/// go eight at a time so that each lane index is fixed in the code.
GYRONOISE_SIMD_CLONES
void modified_segments_consecutive(const double* x, long m, long end, double* out) {
  constexpr int K = 4;
  constexpr int L = detail::kLanes;
  double start[L][K] = {};  // start[lane][stretch]
  long i = 0;
  for (; i + L <= m; i += L)
    for (int l = 0; l < L; ++l)
      for (int k = 0; k < K; ++k) start[l][k] += second_difference(x + k, m, i + l);
  for (int l = 0; i < m; ++i, ++l)
    for (int k = 0; k < K; ++k) start[l][k] += second_difference(x + k, m, i);
  double s[K];
  for (int k = 0; k < K; ++k)  // detail::combine's order
    s[k] = ((start[0][k] + start[1][k]) + (start[2][k] + start[3][k])) +
           ((start[4][k] + start[5][k]) + (start[6][k] + start[7][k]));
  double acc[L][K] = {};
  long j = 0;
  for (; j + L < end; j += L)  // every term of the block moves s
    for (int l = 0; l < L; ++l)
      for (int k = 0; k < K; ++k) {
        acc[l][k] += s[k] * s[k];
        s[k] += third_difference(x + k, m, j + l);
      }
  for (int l = 0; j < end; ++j, ++l)
    for (int k = 0; k < K; ++k) {
      acc[l][k] += s[k] * s[k];
      if (j + 1 < end) s[k] += third_difference(x + k, m, j);
    }
  for (int k = 0; k < K; ++k)
    out[k] = ((acc[0][k] + acc[1][k]) + (acc[2][k] + acc[3][k])) +
             ((acc[4][k] + acc[5][k]) + (acc[6][k] + acc[7][k]));
}

/// Segment length of MVAR at factor m: a fixed multiple of the chunk, at least m, so
/// that the O(m) restart of the running sum costs at most as much as the segment.
long modified_segment_length(long m) {
  return kSumChunk * std::max<long>(1, (m + kSumChunk - 1) / kSumChunk);
}

double modified_sum(const double* x, long m, long n_terms, int threads) {
  const long length = modified_segment_length(m);
  const long n_segments = (n_terms + length - 1) / length;
  std::vector<double> sums(static_cast<std::size_t>(n_segments));
  detail::for_each_chunk(n_segments, threads, [&](long c) {
    const long begin = c * length;
    sums[static_cast<std::size_t>(c)] =
        modified_segment(x, m, begin, std::min(begin + length, n_terms));
  });
  return detail::ordered_total(sums.data(), n_segments);
}

/// TOTVAR term t (i = t + 1): x*[i-m] - 2 x[i] + x*[i+m] with x* the reflected
/// extension (NIST SP 1065 eq. 5.22), read through the index instead of a copy:
/// x*[-j] = 2 x[0] - x[j], x*[N-1+j] = 2 x[N-1] - x[N-1-j].
struct ReflectedSecondDifference {
  const double* x;
  long n;
  long m;
  double left_mirror;   // 2 x[0]
  double right_mirror;  // 2 x[N-1]
  double at(long k) const {
    if (k < 0) return left_mirror - x[-k];
    if (k > n - 1) return right_mirror - x[2 * (n - 1) - k];
    return x[k];
  }
  double operator()(long t) const {
    const long i = t + 1;
    return at(i - m) - 2.0 * x[i] + at(i + m);
  }
};

/// TOTVAR over terms [begin, end): the reflected formula near the ends, the plain
/// (vectorisable) second difference where both neighbours lie inside the record
/// (m <= i <= N-1-m, i.e. m-1 <= t <= N-2-m). Same lanes as one reflected pass.
double total_chunk(const ReflectedSecondDifference& reflected, long begin, long end) {
  const double* x = reflected.x;
  const long m = reflected.m;
  const long inner_begin = std::clamp(m - 1, begin, end);
  const long inner_end = std::clamp(reflected.n - 1 - m, inner_begin, end);
  const auto inside = [x, m](long t) { return x[t + 1 + m] - 2.0 * x[t + 1] + x[t + 1 - m]; };
  detail::Lanes acc{};
  detail::accumulate_squares(acc, begin, begin, inner_begin, reflected);
  detail::accumulate_squares(acc, begin, inner_begin, inner_end, inside);
  detail::accumulate_squares(acc, begin, inner_end, end, reflected);
  return detail::combine(acc);
}

VarianceEstimate overlapping(Estimator e, std::span<const double> x, double tau0, long m,
                             int threads) {
  const long n_terms = term_count(e, static_cast<long>(x.size()), m);
  const int order = info(e).difference.order;
  const double sum = overlapping_sum(x.data(), m, order, n_terms, threads);
  return finish(sum, order == 2 ? 2.0 : 6.0, static_cast<double>(m) * tau0, n_terms);
}

VarianceEstimate non_overlapping(Estimator e, std::span<const double> x, double tau0, long m,
                                 int threads) {
  const long n_terms = term_count(e, static_cast<long>(x.size()), m);
  const double* p = x.data();
  double sum = 0.0;
  const int order = info(e).difference.order;
  if (order == 2)
    sum = detail::chunked_sum_squares(
        n_terms, threads, [p, m](long i) { return second_difference(p, m, i * m); });
  else
    sum = detail::chunked_sum_squares(
        n_terms, threads, [p, m](long i) { return third_difference(p, m, i * m); });
  return finish(sum, order == 2 ? 2.0 : 6.0, static_cast<double>(m) * tau0, n_terms);
}

VarianceEstimate modified(Estimator e, std::span<const double> x, double tau0, long m,
                          int threads) {
  const long n_terms = term_count(e, static_cast<long>(x.size()), m);
  const double tau = static_cast<double>(m) * tau0;
  const double md = static_cast<double>(m);
  VarianceEstimate v = finish(modified_sum(x.data(), m, n_terms, threads), 2.0 * md * md, tau,
                              n_terms);
  if (info(e).time_deviation) v.variance *= tau * tau / 3.0;  // NIST SP 1065 eq. 5.11
  return v;
}

VarianceEstimate total(std::span<const double> x, double tau0, long m, int threads) {
  const long n = static_cast<long>(x.size());
  const long n_terms = term_count(Estimator::totdev, n, m);
  const ReflectedSecondDifference reflected{x.data(), n, m, 2.0 * x.front(), 2.0 * x.back()};
  const long n_chunks = detail::chunk_count(n_terms);
  std::vector<double> sums(static_cast<std::size_t>(n_chunks));
  detail::for_each_chunk(n_chunks, threads, [&](long c) {
    const long begin = c * kSumChunk;
    sums[static_cast<std::size_t>(c)] =
        total_chunk(reflected, begin, std::min(begin + kSumChunk, n_terms));
  });
  const double sum = detail::ordered_total(sums.data(), n_chunks);
  return finish(sum, 2.0, static_cast<double>(m) * tau0, n_terms);
}

VarianceEstimate dispatch(Estimator e, std::span<const double> x, double tau0, long m,
                          int threads) {
  check_arguments(e, x, tau0, m);
  switch (e) {
    case Estimator::adev:
    case Estimator::hdev: return non_overlapping(e, x, tau0, m, threads);
    case Estimator::oadev:
    case Estimator::ohdev: return overlapping(e, x, tau0, m, threads);
    case Estimator::mdev:
    case Estimator::tdev: return modified(e, x, tau0, m, threads);
    case Estimator::totdev: return total(x, tau0, m, threads);
  }
  GYRONOISE_EXPECTS(false && "unknown Estimator value");
  return {};
}

std::vector<VarianceEstimate> overlapping_batch(Estimator e, std::span<const double> x,
                                                double tau0, std::span<const long> ms,
                                                int threads) {
  const int order = info(e).difference.order;
  std::vector<long> n_terms(ms.size());
  for (std::size_t k = 0; k < ms.size(); ++k) {
    check_arguments(e, x, tau0, ms[k]);
    n_terms[k] = term_count(e, static_cast<long>(x.size()), ms[k]);
  }
  const auto sums = overlapping_sums_blocked(x.data(), ms, order, n_terms, threads);
  std::vector<VarianceEstimate> out(ms.size());
  for (std::size_t k = 0; k < ms.size(); ++k)
    out[k] = finish(sums[k], order == 2 ? 2.0 : 6.0, static_cast<double>(ms[k]) * tau0,
                    n_terms[k]);
  return out;
}

}  // namespace

const EstimatorTraits& traits(Estimator e) { return info(e); }
std::string_view name(Estimator e) { return info(e).name; }
std::string_view title(Estimator e) { return info(e).title; }
bool is_time_deviation(Estimator e) { return info(e).time_deviation; }

Estimator parse_estimator(std::string_view text) {
  const std::string wanted = text::lower(text::trim(text));
  for (const auto& i : kInfo)
    if (i.name == wanted) return i.estimator;
  throw InputError("unknown estimator; choose one of " + choices(),
                   {.key = "estimator", .value = std::string(text)});
}

std::vector<Estimator> parse_estimators(std::string_view comma_separated) {
  std::vector<Estimator> out;
  for (const std::string& item : text::comma_list(comma_separated, {.key = "estimator"}, choices())) {
    const Estimator e = parse_estimator(item);
    if (std::find(out.begin(), out.end(), e) == out.end()) out.push_back(e);
  }
  return out;
}

long term_count(Estimator e, long n, long m) {
  if (m < 1 || n < 1) return 0;
  long count = 0;
  switch (e) {
    case Estimator::adev: count = decimated_points(n, m) - 2; break;
    case Estimator::oadev: count = n - 2 * m; break;
    case Estimator::mdev:
    case Estimator::tdev: count = n - 3 * m + 1; break;
    case Estimator::hdev: count = decimated_points(n, m) - 3; break;
    case Estimator::ohdev: count = n - 3 * m; break;
    case Estimator::totdev: count = 2 * m <= n - 1 ? n - 2 : 0; break;
  }
  return std::max<long>(count, 0);
}

long max_averaging_factor(Estimator e, long n) {
  // floor((N-2)/k) always leaves terms (adev/hdev: >= 6 decimated points; the others
  // N - 2m, N - 3m (+1) > 0 for m <= (N-2)/4, totdev 2m <= N - 2).
  return n >= 2 ? (n - 2) / info(e).stop_divisor : 0;
}

long largest_defined_factor(Estimator e, long n) {
  const long needed_terms = (e == Estimator::adev || e == Estimator::hdev) ? 2 : 1;
  // term_count falls as m grows: bisect for the last m that keeps enough terms.
  long lo = 0, hi = std::max<long>(n, 0);
  while (lo < hi) {
    const long mid = lo + (hi - lo + 1) / 2;
    if (term_count(e, n, mid) >= needed_terms) lo = mid; else hi = mid - 1;
  }
  return lo;
}

long minimum_phase_points(Estimator e) { return info(e).stop_divisor + 2; }

void BatchOptions::validate() const {
  if (threads < 1 || threads > 256)
    throw InputError("the number of threads must be between 1 and 256",
                     {.key = "threads", .value = std::to_string(threads)});
}

VarianceEstimate avar(std::span<const double> x, double tau0, long m) {
  return dispatch(Estimator::adev, x, tau0, m, 1);
}
VarianceEstimate oavar(std::span<const double> x, double tau0, long m) {
  return dispatch(Estimator::oadev, x, tau0, m, 1);
}
VarianceEstimate mvar(std::span<const double> x, double tau0, long m) {
  return dispatch(Estimator::mdev, x, tau0, m, 1);
}

namespace detail {

void modified_variances(std::span<const std::span<const double>> stretches, long m,
                        std::span<double> out) {
  GYRONOISE_EXPECTS(stretches.size() == out.size());
  constexpr int kBatch = 4;
  std::size_t k = 0;
  while (k < stretches.size()) {
    const long n_points = static_cast<long>(stretches[k].size());
    const long n_terms = term_count(Estimator::mdev, n_points, m);
    std::size_t same = 1;  // stretches of this length from k on, at most kBatch
    while (same < kBatch && k + same < stretches.size() &&
           static_cast<long>(stretches[k + same].size()) == n_points)
      ++same;
    if (same < kBatch || n_terms < 1 || n_terms > modified_segment_length(m)) {
      out[k] = mvar(stretches[k], 1.0, m).variance;  // one at a time, as mvar() itself
      ++k;
      continue;
    }
    // As modified(): one segment (ordered_total of one sum), finished as dispatch does.
    const double* x[kBatch];
    for (int b = 0; b < kBatch; ++b) x[b] = stretches[k + static_cast<std::size_t>(b)].data();
    double sums[kBatch];
    bool consecutive = true;
    for (int b = 1; b < kBatch; ++b) consecutive = consecutive && x[b] == x[0] + b;
    if (consecutive)
      modified_segments_consecutive(x[0], m, n_terms, sums);
    else
      modified_segments_interleaved<kBatch>(x, m, n_terms, sums);
    const double md = static_cast<double>(m);
    const double tau = md * 1.0;
    for (int b = 0; b < kBatch; ++b)
      out[k + static_cast<std::size_t>(b)] =
          finish(detail::ordered_total(&sums[b], 1), 2.0 * md * md, tau, n_terms).variance;
    k += kBatch;
  }
}

}  // namespace detail
VarianceEstimate tvar(std::span<const double> x, double tau0, long m) {
  return dispatch(Estimator::tdev, x, tau0, m, 1);
}
VarianceEstimate hvar(std::span<const double> x, double tau0, long m) {
  return dispatch(Estimator::hdev, x, tau0, m, 1);
}
VarianceEstimate ohvar(std::span<const double> x, double tau0, long m) {
  return dispatch(Estimator::ohdev, x, tau0, m, 1);
}
VarianceEstimate totvar(std::span<const double> x, double tau0, long m) {
  return dispatch(Estimator::totdev, x, tau0, m, 1);
}

VarianceEstimate variance(Estimator e, std::span<const double> x, double tau0, long m) {
  return dispatch(e, x, tau0, m, 1);
}

std::vector<VarianceEstimate> variances(Estimator e, std::span<const double> x, double tau0,
                                        std::span<const long> ms,
                                        const BatchOptions& options) {
  options.validate();
  if (ms.empty()) return {};
  if (e == Estimator::oadev || e == Estimator::ohdev)
    return overlapping_batch(e, x, tau0, ms, options.threads);
  std::vector<VarianceEstimate> out;
  out.reserve(ms.size());
  for (const long m : ms) out.push_back(dispatch(e, x, tau0, m, options.threads));
  return out;
}

}  // namespace gyronoise::analysis
