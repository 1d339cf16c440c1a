// Running window sums for PID-DAVAR's indices (window_moments.hpp; docs/pid-davar.md,
// "Running sums").
#include "window_moments.hpp"

#include <cstdlib>

#include "gyronoise/core/error.hpp"

namespace gyronoise::analysis::detail {
namespace {

/// Cost of moving [b0, e0) to [b1, e1) term by term, against summing [b1, e1) afresh.
bool cheaper_afresh(long b0, long e0, long b1, long e1) {
  if (b1 >= e0 || e1 <= b0) return true;  // disjoint
  return std::labs(b1 - b0) + std::labs(e1 - e0) >= e1 - b1;
}

}  // namespace

WindowMoments::WindowMoments(std::span<const double> y, int order) : y_(y), order_(order) {
  GYRONOISE_EXPECTS(order == 2 || order == 4);
}

template <int Order>
void WindowMoments::add_terms(long begin, long end, double sign) {
  for (long i = begin; i < end; ++i) {
    // The same expression for a sample entering and leaving: the two cancel exactly.
    const double t = y_[static_cast<std::size_t>(i)] - centre_;
    const double t2 = t * t;
    const std::array<double, 4> terms{sign * t, sign * t2, sign * (t2 * t), sign * (t2 * t2)};
    for (std::size_t p = 0; p < static_cast<std::size_t>(Order); ++p) {  // CompensatedSum::add
      const double s = sum_[p] + terms[p];
      const double bp = s - sum_[p];
      compensation_[p] += (sum_[p] - (s - bp)) + (terms[p] - bp);
      sum_[p] = s;
    }
  }
}

void WindowMoments::add_range(long begin, long end, double sign) {
  if (order_ == 4)
    add_terms<4>(begin, end, sign);
  else
    add_terms<2>(begin, end, sign);
}

void WindowMoments::move_to(long begin, long end) {
  GYRONOISE_EXPECTS(0 <= begin && begin < end && end <= static_cast<long>(y_.size()));
  if (cheaper_afresh(begin_, end_, begin, end)) {
    sum_ = {};
    compensation_ = {};
    add_range(begin, end, 1.0);
  } else {
    if (begin < begin_) add_range(begin, begin_, 1.0);
    if (begin > begin_) add_range(begin_, begin, -1.0);
    if (end > end_) add_range(end_, end, 1.0);
    if (end < end_) add_range(end, end_, -1.0);
  }
  begin_ = begin;
  end_ = end;
}

void WindowMoments::recentre(double centre) {
  centre_ = centre;
  sum_ = {};
  compensation_ = {};
  add_range(begin_, end_, 1.0);
}

double WindowMoments::mean_offset() const {
  return total(0) / static_cast<double>(count());
}

double WindowMoments::central_moment(int p) const {
  // Raw moments about the centre, M_p = S_p / n, shifted to the mean mu = M_1:
  // m2 = M2 - mu^2, m4 = M4 - 4 mu M3 + 6 mu^2 M2 - 3 mu^4 (binomial expansion).
  const double n = static_cast<double>(count());
  const double mu = total(0) / n;
  const double m2_raw = total(1) / n;
  if (p == 2) return m2_raw - mu * mu;
  GYRONOISE_EXPECTS(p == 4 && order_ == 4);
  const double m3_raw = total(2) / n;
  const double m4_raw = total(3) / n;
  const double mu2 = mu * mu;
  return m4_raw - 4.0 * mu * m3_raw + 6.0 * mu2 * m2_raw - 3.0 * mu2 * mu2;
}

void WindowDifferenceSquares::add_range(long begin, long end, double sign) {
  for (long i = begin; i < end; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const double d = y_[u + 1] - y_[u];
    sum_.add(sign * (d * d));
  }
}

void WindowDifferenceSquares::move_to(long begin, long end) {
  GYRONOISE_EXPECTS(0 <= begin && begin + 1 < end && end <= static_cast<long>(y_.size()));
  const long first = begin, last = end - 1;  // differences [begin, end - 1)
  if (cheaper_afresh(begin_, end_, first, last)) {
    sum_ = {};
    add_range(first, last, 1.0);
  } else {
    if (first < begin_) add_range(first, begin_, 1.0);
    if (first > begin_) add_range(begin_, first, -1.0);
    if (last > end_) add_range(end_, last, 1.0);
    if (last < end_) add_range(last, end_, -1.0);
  }
  begin_ = first;
  end_ = last;
}

}  // namespace gyronoise::analysis::detail
