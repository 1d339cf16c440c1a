#include "flicker.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Eigenvalues>

#include "gyronoise/core/error.hpp"
#include "gyronoise/simulator/expected.hpp"

namespace gyronoise::simulator {

void kasdin_taps(std::span<double> out) {
  // Kasdin & Walter (1992), eq. (11) with alpha = 1. The division is off the
  // dependency chain (only the multiplication is), so this runs at ~1 ns a tap.
  double h = 1.0;
  for (std::size_t k = 0; k < out.size(); ++k) {
    if (k > 0) h *= (static_cast<double>(k) - 0.5) / static_cast<double>(k);
    out[k] = h;
  }
}

ExactFlicker::ExactFlicker(std::size_t n, NormalSource& white, int threads) : conv_(n, threads) {
  // The source advances by exactly n draws (the convolver draws its input once).
  conv_.run([&](std::span<double> x) { white.fill(x); }, [](std::span<double> h) { kasdin_taps(h); });
}

void StreamingFlickerOptions::validate() const {
  auto fail = [](const char* key, double value, const char* rule) {
    throw InputError(rule, {.source = "streaming flicker", .key = key, .value = std::to_string(value)});
  };
  if (max_m < 1) fail("max_m", static_cast<double>(max_m), "must be >= 1");
  if (!(step > 0.0 && step <= 2.0)) fail("step", step, "must be in (0, 2]");
  if (!(low_margin > 0.0 && low_margin <= 1.0)) fail("low_margin", low_margin, "must be in (0, 1]");
  if (!(u_max > 1.0 && std::isfinite(u_max))) fail("u_max", u_max, "must be > 1 and finite");
}

namespace {

/// 1 - p_i p_j with p = 1/(1+u), without cancellation for slow sections.
double one_minus_product(double ui, double uj) { return (ui + uj + ui * uj) / ((1.0 + ui) * (1.0 + uj)); }

void add_section(StreamingFlickerDesign& d, double u, double gain) {
  d.u.push_back(u);
  d.poles.push_back(1.0 / (1.0 + u));
  d.lambdas.push_back(std::log1p(u));
  d.gains.push_back(gain);
}

/// gamma(k) = sum_j beta_j p_j^k for k >= 1 and gamma(0) = sum_j beta_j + white_part, from
/// the impulse response h[0] = d + sum c_i, h[k] = sum_i c_i p_i^k (k >= 1).
void exact_autocovariance(StreamingFlickerDesign& d) {
  const std::size_t k = d.poles.size();
  double h0 = d.feedthrough;
  for (double c : d.gains) h0 += c;
  double gamma0 = h0 * h0;
  d.avar_weights.assign(k, 0.0);
  for (std::size_t j = 0; j < k; ++j) {
    double s = h0;
    for (std::size_t i = 0; i < k; ++i) {
      const double cross = d.gains[i] * d.poles[i] * d.poles[j] / one_minus_product(d.u[i], d.u[j]);
      s += cross;
      gamma0 += d.gains[j] * cross;
    }
    d.avar_weights[j] = d.gains[j] * s;
  }
  double sum_beta = 0.0;
  for (double b : d.avar_weights) sum_beta += b;
  d.white_part = gamma0 - sum_beta;
}

/// The stationary state covariance S_ij = c_i c_j / (1 - p_i p_j) is a Cauchy-like
/// matrix, far too ill-conditioned for a Cholesky factor; a symmetric eigendecomposition
/// with the (rounding-level) negative eigenvalues clipped gives F = V sqrt(max(L, 0)).
void initial_factor(StreamingFlickerDesign& d) {
  const auto k = static_cast<Eigen::Index>(d.poles.size());
  Eigen::MatrixXd cov(k, k);
  for (Eigen::Index i = 0; i < k; ++i)
    for (Eigen::Index j = 0; j < k; ++j) {
      const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
      cov(i, j) = d.gains[ui] * d.gains[uj] / one_minus_product(d.u[ui], d.u[uj]);
    }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
  const Eigen::MatrixXd f = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  d.initial_factor.resize(static_cast<std::size_t>(k * k));
  for (Eigen::Index i = 0; i < k; ++i)
    for (Eigen::Index j = 0; j < k; ++j) d.initial_factor[static_cast<std::size_t>(i * k + j)] = f(i, j);
}

}  // namespace

StreamingFlickerDesign design_streaming_flicker(const StreamingFlickerOptions& options) {
  options.validate();
  const double pi = std::numbers::pi;
  const double h = options.step;
  const double u_min = options.low_margin / static_cast<double>(options.max_m);
  StreamingFlickerDesign d;
  d.max_m = options.max_m;
  // Below u_min: one section for the missing (1/pi) int_0^{u_l} u^-1/2/(zeta+u) du
  // = (2/pi) sqrt(u_l)/zeta (1 - u_l/(3 zeta) + ...), u_l = u_min e^{-h/2} (the lower
  // edge of the first node's trapezoid cell).
  const double u_low = u_min * std::exp(-0.5 * h);
  add_section(d, u_low / 3.0, (2.0 / pi) * std::sqrt(u_low) / (1.0 + u_low / 3.0));
  // The trapezoid nodes: weight (h/pi) sqrt(u) / (1 + u) for a section 1/(1 - z^-1/(1+u)).
  const auto nodes = static_cast<long>(std::floor(std::log(options.u_max / u_min) / h)) + 1;
  for (long i = 0; i < nodes; ++i) {
    const double u = u_min * std::exp(static_cast<double>(i) * h);
    add_section(d, u, (h / pi) * std::sqrt(u) / (1.0 + u));
  }
  // Above the last cell: (1/pi) int_{u_h}^inf u^-1/2/(1+u) du ~ (2/pi)/sqrt(u_h), white.
  const double u_high = d.u.back() * std::exp(0.5 * h);
  d.feedthrough = (2.0 / pi) / std::sqrt(u_high);
  exact_autocovariance(d);
  initial_factor(d);
  return d;
}

double streaming_flicker_avar_unit(const StreamingFlickerDesign& design, long m) {
  GYRONOISE_EXPECTS(m >= 1);
  double avar = design.white_part / static_cast<double>(m);
  for (std::size_t j = 0; j < design.poles.size(); ++j)
    avar += design.avar_weights[j] * ar1_avar_unit(design.lambdas[j], m);
  return avar;
}

double streaming_flicker_departure(const StreamingFlickerDesign& design) {
  double worst = 0.0;
  for (long m = 1; m <= design.max_m; m *= 2) {
    const double ratio = std::sqrt(streaming_flicker_avar_unit(design, m) / kasdin_flicker_avar_unit(m));
    worst = std::max(worst, std::fabs(ratio - 1.0));
    if (m > design.max_m / 2) break;
  }
  return worst;
}

StreamingFlicker::StreamingFlicker(const StreamingFlickerDesign& design, NormalSource white)
    : design_(design), white_(std::move(white)) {
  const std::size_t k = design_.poles.size();
  GYRONOISE_EXPECTS(k >= 1 && design_.gains.size() == k && design_.initial_factor.size() == k * k);
  std::vector<double> z(k);
  for (double& v : z) v = white_();
  const std::size_t padded = (k + 3) / 4 * 4;
  pole_.assign(padded, 0.0);
  gain_.assign(padded, 0.0);
  state_.assign(padded, 0.0);
  for (std::size_t i = 0; i < k; ++i) {
    pole_[i] = design_.poles[i];
    gain_[i] = design_.gains[i];
    double x0 = 0.0;  // row i of F z, in a fixed order
    for (std::size_t j = 0; j < k; ++j) x0 += design_.initial_factor[i * k + j] * z[j];
    state_[i] = x0;
  }
}

void StreamingFlicker::generate(std::span<double> out) {
  const std::size_t padded = state_.size();
  const double d = design_.feedthrough;
  double* x = state_.data();
  const double* p = pole_.data();
  const double* c = gain_.data();
  constexpr std::size_t kBlock = 1024;
  double w[kBlock];
  for (std::size_t begin = 0; begin < out.size(); begin += kBlock) {
    const std::size_t count = std::min(kBlock, out.size() - begin);
    white_.fill(std::span<double>(w, count));
    for (std::size_t n = 0; n < count; ++n) {
      const double wn = w[n];
      double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
      for (std::size_t i = 0; i < padded; i += 4) {
        x[i] = p[i] * x[i] + c[i] * wn;
        x[i + 1] = p[i + 1] * x[i + 1] + c[i + 1] * wn;
        x[i + 2] = p[i + 2] * x[i + 2] + c[i + 2] * wn;
        x[i + 3] = p[i + 3] * x[i + 3] + c[i + 3] * wn;
        s0 += x[i];
        s1 += x[i + 1];
        s2 += x[i + 2];
        s3 += x[i + 3];
      }
      out[begin + n] = d * wn + ((s0 + s1) + (s2 + s3));
    }
  }
}

}  // namespace gyronoise::simulator
