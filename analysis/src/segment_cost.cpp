// PELT's inner loop over its candidates (segment_cost.hpp): the cost of [s, t) for
// every candidate s, compiled for SSE2, AVX2 and AVX-512F (est_simd.hpp). The same
// inline formula as SegmentCosts::operator(), contraction off: bit-identical values.
#include <vector>

#include "est_simd.hpp"
#include "segment_cost.hpp"

namespace gyronoise::analysis::detail {

namespace {

template <CostModel Model, bool Mbic>
[[gnu::always_inline]] inline void values_kernel(const CostShape& shape, const PrefixArrays& p,
                                                 const CandidateColumns& c, long t,
                                                 double* __restrict out) {
  CostShape k = shape;
  k.model = Model;
  k.mbic = Mbic;
  const double td = static_cast<double>(t);
  const auto at = static_cast<std::size_t>(t);
  const double h1 = p.hi1[at], l1 = p.lo1[at], h2 = p.hi2[at], l2 = p.lo2[at];
  const double* __restrict s = c.s.data();
  const double* __restrict base = c.base.data();
  const double* __restrict hi1 = c.hi1.data();
  const double* __restrict lo1 = c.lo1.data();
  const double* __restrict hi2 = c.hi2.data();
  const double* __restrict lo2 = c.lo2.data();
  const std::size_t count = c.size();
  for (std::size_t i = 0; i < count; ++i) {
    const double s1 = (h1 - hi1[i]) + (l1 - lo1[i]);
    const double s2 = (h2 - hi2[i]) + (l2 - lo2[i]);
    out[i] = base[i] + segment_value(k, td - s[i], s1, s2);
  }
}

}  // namespace

GYRONOISE_SIMD_CLONES
void segment_values_batch(const CostShape& shape, const PrefixArrays& sums,
                          const CandidateColumns& c, long t, double* out) {
  switch (shape.model) {
    case CostModel::variance:
      if (shape.mbic) return values_kernel<CostModel::variance, true>(shape, sums, c, t, out);
      return values_kernel<CostModel::variance, false>(shape, sums, c, t, out);
    case CostModel::mean_variance:
      if (shape.mbic) return values_kernel<CostModel::mean_variance, true>(shape, sums, c, t, out);
      return values_kernel<CostModel::mean_variance, false>(shape, sums, c, t, out);
    case CostModel::block_variance:
      if (shape.mbic) return values_kernel<CostModel::block_variance, true>(shape, sums, c, t, out);
      return values_kernel<CostModel::block_variance, false>(shape, sums, c, t, out);
  }
}

}  // namespace gyronoise::analysis::detail
