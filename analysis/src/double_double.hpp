#pragma once
// Double-double arithmetic (a value hi + lo, about 106 bits), for sums whose difference
// cancels many digits: the fast per-window noise identification (window_noise_id.cpp)
// subtracts running sums over the whole record. The error-free transformations are
// Knuth's two-sum and Dekker's product (T. J. Dekker, "A floating-point technique for
// extending the available precision", Numer. Math. 18, 1971), with the renormalisations
// of the QD library (Hida, Li and Bailey 2001). Contraction into FMA would break them:
// the including file switches it off (docs/davar-noise-id.md, "Precision").
#include <cmath>

namespace gyronoise::analysis::detail {

struct DoubleDouble {
  double hi = 0.0;
  double lo = 0.0;
};

/// s + e = a + b exactly (Knuth).
inline DoubleDouble two_sum(double a, double b) {
  const double s = a + b;
  const double bb = s - a;
  return {s, (a - (s - bb)) + (b - bb)};
}
/// s + e = a + b exactly, for |a| >= |b| (or a = 0).
inline DoubleDouble quick_two_sum(double a, double b) {
  const double s = a + b;
  return {s, b - (s - a)};
}
/// a = hi + lo with hi and lo of at most 26 significant bits (Dekker's split; an
/// integer below 2^26 splits into itself and 0).
struct Split {
  double value, hi, lo;
  explicit Split(double a) : value(a) {
    constexpr double kSplitter = 134217729.0;  // 2^27 + 1
    const double t = kSplitter * a;
    hi = t - (t - a);
    lo = a - hi;
  }
};
/// p + e = a * b exactly (Dekker; no overflow for the magnitudes of phase data).
inline DoubleDouble two_product(const Split& a, const Split& b) {
  const double p = a.value * b.value;
  return {p, ((a.hi * b.hi - p) + a.hi * b.lo + a.lo * b.hi) + a.lo * b.lo};
}
inline DoubleDouble two_product(double a, double b) { return two_product(Split(a), Split(b)); }

inline DoubleDouble operator+(DoubleDouble a, DoubleDouble b) {
  DoubleDouble s = two_sum(a.hi, b.hi);
  const DoubleDouble t = two_sum(a.lo, b.lo);
  s.lo += t.hi;
  s = quick_two_sum(s.hi, s.lo);
  s.lo += t.lo;
  return quick_two_sum(s.hi, s.lo);
}
inline DoubleDouble operator-(DoubleDouble a) { return {-a.hi, -a.lo}; }
inline DoubleDouble operator-(DoubleDouble a, DoubleDouble b) { return a + (-b); }
inline DoubleDouble operator*(DoubleDouble a, double b) {
  DoubleDouble p = two_product(a.hi, b);
  p.lo += a.lo * b;
  return quick_two_sum(p.hi, p.lo);
}
inline DoubleDouble operator*(DoubleDouble a, DoubleDouble b) {
  DoubleDouble p = two_product(a.hi, b.hi);
  p.lo += a.hi * b.lo + a.lo * b.hi;
  return quick_two_sum(p.hi, p.lo);
}
/// Three Newton-like correction steps (QD's accurate division).
inline DoubleDouble operator/(DoubleDouble a, DoubleDouble b) {
  const double q1 = a.hi / b.hi;
  DoubleDouble r = a - b * q1;
  const double q2 = r.hi / b.hi;
  r = r - b * q2;
  const double q3 = r.hi / b.hi;
  return quick_two_sum(q1, q2) + DoubleDouble{q3, 0.0};
}
inline DoubleDouble operator/(DoubleDouble a, double b) { return a / DoubleDouble{b, 0.0}; }

/// A running sum of exact products: hi carries the sum, lo the rounding errors of every
/// addition and product (Ogita, Rump and Oishi's Sum2/Dot2, "Accurate sum and dot
/// product", SIAM J. Sci. Comput. 26, 2005): as accurate as a sum in twice the precision.
struct CompensatedSum {
  double hi = 0.0;
  double lo = 0.0;
  void add(double v) {
    const DoubleDouble s = two_sum(hi, v);
    hi = s.hi;
    lo += s.lo;
  }
  void add_product(const Split& a, const Split& b) {
    const DoubleDouble p = two_product(a, b);
    const DoubleDouble s = two_sum(hi, p.hi);
    hi = s.hi;
    lo += s.lo + p.lo;
  }
  DoubleDouble value() const { return two_sum(hi, lo); }
};

/// a - b for two readings of one running sum.
inline DoubleDouble difference(const CompensatedSum& a, const CompensatedSum& b) {
  return a.value() - b.value();
}

}  // namespace gyronoise::analysis::detail
