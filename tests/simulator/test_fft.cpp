// The four-step FFT and the cyclic + negacyclic causal convolution against direct sums.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "fft.hpp"
#include "random.hpp"

using namespace gyronoise::simulator;
using Complex = std::complex<double>;

namespace {

std::vector<double> normals(std::size_t n, std::uint64_t seed) {
  NormalSource s(seed, 0, StreamTerm::angle_random_walk);
  std::vector<double> v(n);
  s.fill(v);
  return v;
}

// Direct O(n^2) DFT in long double: the reference.
std::vector<Complex> direct_dft(const std::vector<Complex>& x, double sign) {
  const std::size_t n = x.size();
  std::vector<Complex> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    long double re = 0, im = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const long double a = sign * 2.0L * std::numbers::pi_v<long double> * static_cast<long double>((j * k) % n) / n;
      re += x[j].real() * std::cos(a) - x[j].imag() * std::sin(a);
      im += x[j].real() * std::sin(a) + x[j].imag() * std::cos(a);
    }
    out[k] = {static_cast<double>(re), static_cast<double>(im)};
  }
  return out;
}

}  // namespace

TEST(FftShape, IsFiveSmoothAndBalanced) {
  EXPECT_EQ(choose_fft_shape(1).m, 1u);
  EXPECT_EQ(choose_fft_shape(7).m, 8u);
  EXPECT_EQ(choose_fft_shape(4097).m, 4320u);
  const FftShape s = choose_fft_shape(5000000);
  EXPECT_EQ(s.m, 5000000u);
  EXPECT_EQ(s.n1 * s.n2, s.m);
  EXPECT_GE(s.n1, s.n2);
  EXPECT_LE(s.n1, 2 * s.n2 + 1000);  // balanced: both near sqrt(m)
}

// Absolute error ~ eps * pi (the angle is formed in double), i.e. a few ulp of 1.
TEST(RootsOfUnity, AccurateToFewUlp) {
  const std::size_t r = 4999999;  // not a power of two: the split is uneven
  const RootsOfUnity roots(r);
  for (std::size_t p : {0ul, 1ul, 12345ul, r / 2, r - 1}) {
    const long double a = -2.0L * std::numbers::pi_v<long double> * p / r;
    EXPECT_NEAR(roots(p).real(), static_cast<double>(std::cos(a)), 1e-15);
    EXPECT_NEAR(roots(p).imag(), static_cast<double>(std::sin(a)), 1e-15);
  }
}

// Forward against the direct DFT (in the documented transposed order) and back, for a
// single transform and for four-step shapes with n2 > 1, with and without the half-bin
// twist. Tolerance: ~log2(M) eps relative to the spectrum's size (sqrt(M) for unit data).
TEST(FourStepFft, MatchesDirectDftAndInverts) {
  for (FftShape shape : {FftShape{60, 60, 1}, FftShape{60, 12, 5}, FftShape{96, 8, 12}, FftShape{45, 9, 5},
                         FftShape{360, 9, 40}}) {  // n2 > 32: the twiddles are re-anchored
    for (bool twist : {false, true}) {
      const auto re = normals(shape.m, shape.n2 * 100 + twist), im = normals(shape.m, shape.n2 * 100 + 7 + twist);
      std::vector<Complex> x(shape.m), twisted(shape.m);
      for (std::size_t j = 0; j < shape.m; ++j) {
        x[j] = {re[j], im[j]};
        const double a = twist ? -std::numbers::pi * static_cast<double>(j) / static_cast<double>(shape.m) : 0.0;
        twisted[j] = x[j] * Complex(std::cos(a), std::sin(a));
      }
      const auto reference = direct_dft(twisted, -1.0);
      FourStepFft fft(shape, 2);
      std::vector<Complex> y = x;
      fft.forward(y.data(), twist);
      const double m = static_cast<double>(shape.m);
      const double tolerance = 2e-15 * std::sqrt(m) * std::log2(2.0 * m);
      for (std::size_t k = 0; k < shape.m; ++k) {
        EXPECT_NEAR(y[fft.position(k)].real(), reference[k].real(), tolerance) << "k=" << k;
        EXPECT_NEAR(y[fft.position(k)].imag(), reference[k].imag(), tolerance) << "k=" << k;
      }
      fft.inverse(y.data(), twist);
      for (std::size_t j = 0; j < shape.m; ++j) {
        EXPECT_NEAR(y[j].real() / m, x[j].real(), 2e-15 * std::log2(2.0 * m) * (1.0 + std::abs(x[j])));
        EXPECT_NEAR(y[j].imag() / m, x[j].imag(), 2e-15 * std::log2(2.0 * m) * (1.0 + std::abs(x[j])));
      }
    }
  }
}

// The causal convolution against the direct sum in long double, for odd and even
// lengths, single and four-step shapes, and the Kasdin taps used by the flicker
// generator. Relative to the output's scale the error is a few eps * log2(n).
TEST(CausalConvolver, MatchesDirectConvolution) {
  for (std::size_t n : {1ul, 2ul, 3ul, 7ul, 100ul, 1001ul, 4097ul}) {
    const auto x = normals(n, n), h = normals(n, n + 1);
    std::vector<double> reference(n);
    double scale = 0;
    for (std::size_t t = 0; t < n; ++t) {
      long double s = 0;
      for (std::size_t k = 0; k <= t; ++k) s += static_cast<long double>(h[k]) * x[t - k];
      reference[t] = static_cast<double>(s);
      scale = std::max(scale, std::fabs(reference[t]));
    }
    for (std::size_t limit : {8192ul, 4ul}) {  // 4: force the four-step path
      const FftShape shape = choose_fft_shape((n + 1) / 2, limit);
      for (int threads : {1, 2}) {
        CausalConvolver conv(n, threads, &shape);
        conv.run([&](std::span<double> d) { std::copy(x.begin(), x.end(), d.begin()); },
                 [&](std::span<double> d) { std::copy(h.begin(), h.end(), d.begin()); });
        const auto r = conv.result();
        ASSERT_EQ(r.size(), n);
        for (std::size_t t = 0; t < n; ++t)
          ASSERT_NEAR(r[t], reference[t], 1e-14 * (scale + 1.0) * std::log2(2.0 * static_cast<double>(n))) << "n=" << n << " t=" << t;
      }
    }
  }
}

TEST(CausalConvolver, ResultDoesNotDependOnThreads) {
  const std::size_t n = 50000;
  const auto x = normals(n, 5), h = normals(n, 6);
  std::vector<double> first;
  for (int threads : {1, 2, 3}) {
    const auto r = causal_convolution(x, h, threads);
    if (first.empty())
      first = r;
    else
      EXPECT_EQ(r, first) << "threads=" << threads;
  }
}

// The four-step cyclic + negacyclic convolution against the textbook 2n-point method
// (Eigen's FFT directly) on a record too long for the direct sum: both are exact up to
// rounding, so they agree to ~1e-13 of the output's scale.
TEST(CausalConvolver, MatchesTextbookZeroPaddedMethod) {
  const std::size_t n = 300000;  // above the single-FFT limit; 2n 5-smooth (kissfft is O(n^2) on primes)
  const auto x = normals(n, 41);
  std::vector<double> h(n);
  double v = 1.0;
  for (std::size_t k = 0; k < n; ++k) {  // the Kasdin flicker taps
    if (k > 0) v *= (static_cast<double>(k) - 0.5) / static_cast<double>(k);
    h[k] = v;
  }
  const auto fast = causal_convolution(x, h, 2);
  const auto reference = causal_convolution_reference(x, h);
  ASSERT_EQ(fast.size(), reference.size());
  double scale = 0.0, worst = 0.0;
  for (std::size_t t = 0; t < n; ++t) {
    scale = std::max(scale, std::fabs(reference[t]));
    worst = std::max(worst, std::fabs(fast[t] - reference[t]));
  }
  EXPECT_LT(worst, 1e-12 * scale);
}
