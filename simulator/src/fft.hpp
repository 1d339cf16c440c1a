#pragma once
// Large FFTs and the causal (linear) convolution behind the exact flicker generator.
//
// Eigen's FFT module (kissfft backend; FFTW is GPL and not used) is fast while a
// transform fits in cache but slow beyond: a real transform of 2^24 points takes
// ~1.5 s on the reference machine. FourStepFft therefore splits an M-point complex
// DFT into n2 DFTs of n1 points and n1 DFTs of n2 points (D. H. Bailey, "FFTs in
// external or hierarchical memory", J. Supercomputing 4, 1990: the "four-step" FFT),
// each done by Eigen/kissfft in cache, with the twiddle factors between them.
//
// CausalConvolver computes the first n samples of the linear convolution of two real
// n-sample sequences without the usual 2n-point zero-padded transform pair: with both
// sequences zero-padded to L >= n, the linear convolution c satisfies, for t < L,
//   cyclic_L(x, h)[t] = c[t] + c[t + L],   negacyclic_L(x, h)[t] = c[t] - c[t + L],
// so c[t] = (cyclic + negacyclic) / 2. The cyclic part uses the even frequencies
// 2 pi k / L and the negacyclic part the odd ones pi (2k + 1) / L of the 2L-point
// transform; each is a real L-point problem done as an L/2-point complex FFT.
// Peak memory: three buffers of L doubles (the result and two work buffers), i.e.
// ~3x the output, against ~5x for the textbook 2n-point method. Work is the same.
#include <complex>
#include <cstddef>
#include <functional>
#include <span>
#include <vector>

#include "large_buffer.hpp"

namespace gyronoise::simulator {

/// An M = n1 * n2 point complex DFT; M, n1, n2 all 2^a 3^b 5^c (kissfft's fast radices).
struct FftShape {
  std::size_t m = 1;
  std::size_t n1 = 1;  ///< length of the row transforms (contiguous)
  std::size_t n2 = 1;  ///< length of the column transforms; 1 = a single Eigen FFT
};

/// Smallest 5-smooth M >= min_points. For M <= single_fft_limit one Eigen FFT (n2 = 1);
/// above it the most balanced factorisation n1 >= n2.
FftShape choose_fft_shape(std::size_t min_points, std::size_t single_fft_limit = 8192);

/// exp(-2 pi i p / R) for integer p, from two tables of ~sqrt(R) entries (one complex
/// product per value; error ~2 ulp, against ~p ulp for a running product).
class RootsOfUnity {
 public:
  explicit RootsOfUnity(std::size_t r);
  /// Precondition: p < order() (not checked: this is the inner loop of every pass).
  std::complex<double> operator()(std::size_t p) const {
    const std::complex<double> a = coarse_[p >> shift_], b = fine_[p & mask_];
    return {a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real()};
  }
  std::size_t order() const { return r_; }

 private:
  std::size_t r_;
  unsigned shift_;
  std::size_t mask_;
  std::vector<std::complex<double>> coarse_, fine_;
};

/// In-place four-step complex FFT. Deterministic: results do not depend on `threads`.
class FourStepFft {
 public:
  FourStepFft(FftShape shape, int threads = 1);
  const FftShape& shape() const { return shape_; }

  /// Forward DFT X[k] = sum_j x[j] exp(-2 pi i j k / M) of natural-order data. With
  /// pre_twist, x[j] is first multiplied by exp(-i pi j / M). The output is in
  /// transposed order: X[k2 + n2 k1] at index k2 * n1 + k1 (see position()).
  void forward(std::complex<double>* data, bool pre_twist = false) const;
  /// Unscaled inverse of forward: takes transposed order, returns natural order
  /// x[j] = sum_k X[k] exp(+2 pi i j k / M), then (post_twist) times exp(+i pi j / M).
  void inverse(std::complex<double>* data, bool post_twist = false) const;
  /// Index of DFT bin k in forward()'s output.
  std::size_t position(std::size_t k) const { return (k % shape_.n2) * shape_.n1 + k / shape_.n2; }

 private:
  void column_pass(std::complex<double>* data, bool forward, bool twist) const;
  void row_pass(std::complex<double>* data, bool forward) const;
  FftShape shape_;
  int threads_;
  RootsOfUnity roots_m_;   ///< order M: the four-step twiddles
  RootsOfUnity roots_2m_;  ///< order 2M: the half-bin twist
};

/// The first n samples of the linear convolution of two real n-sample sequences,
/// c[t] = sum_{k<=t} h[k] x[t-k], by cyclic + negacyclic FFT convolution (see above).
/// The inputs are produced by callbacks: fill_x is called once, fill_h (cheap to
/// recompute) twice and must write the same n values into its argument both times.
class CausalConvolver {
 public:
  using Fill = std::function<void(std::span<double>)>;

  /// shape: forced FFT shape (tests); default choose_fft_shape(ceil(n / 2)).
  explicit CausalConvolver(std::size_t n, int threads = 1, const FftShape* shape = nullptr);

  /// Runs the convolution; the result stays in this object (see result()).
  void run(const Fill& fill_x, const Fill& fill_h);
  /// The n output samples (valid after run()).
  std::span<const double> result() const;
  std::span<double> result();
  std::size_t size() const { return n_; }
  /// Doubles held at the peak of run(): 3 L (the result and two work buffers).
  std::size_t peak_doubles() const { return 3 * 2 * fft_.shape().m; }

 private:
  void load(LargeBuffer<std::complex<double>>& buffer, const Fill& fill);
  std::size_t n_;
  int threads_;
  FourStepFft fft_;
  RootsOfUnity roots_l_;  ///< order L = 2M
  RootsOfUnity roots_2l_; ///< order 2L (the odd-bin offset exp(-i pi / L))
  LargeBuffer<std::complex<double>> result_;
};

/// Convenience: first n samples of x * h (x.size() == h.size() == n).
std::vector<double> causal_convolution(std::span<const double> x, std::span<const double> h,
                                       int threads = 1);

/// The textbook method, kept as a reference for tests and benchmarks: x and h
/// zero-padded to 2n, two real forward FFTs, a product and one inverse, all with Eigen's
/// FFT directly (what allantools' Kasdin generator does with numpy). ~5x the output's
/// memory and, beyond the cache, several times slower than CausalConvolver.
std::vector<double> causal_convolution_reference(std::span<const double> x, std::span<const double> h);

}  // namespace gyronoise::simulator
