#include "fft.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>

#include <unsupported/Eigen/FFT>

#include "gyronoise/core/error.hpp"
#include "parallel.hpp"

namespace gyronoise::simulator {
namespace {

using Complex = std::complex<double>;

// Complex products written out: no operand here is ever non-finite, so the C99 Annex G
// inf/nan recovery that std::complex's operator* may carry is never needed.
inline Complex mul(Complex a, Complex b) {
  return {a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real()};
}
inline Complex times_i(Complex a) { return {-a.imag(), a.real()}; }

bool is_5_smooth(std::size_t n) {
  for (std::size_t p : {2u, 3u, 5u})
    while (n % p == 0) n /= p;
  return n == 1;
}

}  // namespace

namespace {

/// An Eigen FFT that does not scale its inverse (scaling is folded into the products).
/// Eigen caches its kissfft plans (twiddles) per object; one object per thread, kept
/// for the thread's life, saves recomputing them for every pass and every record.
struct Plans {
  Eigen::FFT<double> fft;
  std::vector<Complex> row, in, out;  ///< per-worker scratch, kept across passes
  Plans() { fft.SetFlag(Eigen::FFT<double>::Unscaled); }
  void run(Complex* dst, const Complex* src, std::size_t n, bool forward) {
    if (forward)
      fft.fwd(dst, src, static_cast<Eigen::Index>(n));
    else
      fft.inv(dst, src, static_cast<Eigen::Index>(n));
  }
};

Plans& thread_plans() {
  thread_local Plans plans;
  return plans;
}

// Columns gathered per block of the column pass: 8 complex = two 64-byte cache lines.
constexpr std::size_t kColumnBlock = 8;

}  // namespace

FftShape choose_fft_shape(std::size_t min_points, std::size_t single_fft_limit) {
  std::size_t m = std::max<std::size_t>(min_points, 1);
  while (!is_5_smooth(m)) ++m;  // 5-smooth numbers are dense: a few steps at most
  FftShape shape{m, m, 1};
  if (m <= single_fft_limit) return shape;
  // Most balanced factorisation: the largest divisor n2 <= sqrt(m) (divisors of a
  // 5-smooth number are 5-smooth).
  for (auto n2 = static_cast<std::size_t>(std::sqrt(static_cast<double>(m))); n2 >= 1; --n2) {
    if (m % n2 == 0) {
      shape.n2 = n2;
      shape.n1 = m / n2;
      break;
    }
  }
  return shape;
}

RootsOfUnity::RootsOfUnity(std::size_t r) : r_(std::max<std::size_t>(r, 1)) {
  // Table split p = hi * 2^shift + lo with 2^shift ~ sqrt(r).
  shift_ = static_cast<unsigned>((std::bit_width(r_) + 1) / 2);
  mask_ = (std::size_t{1} << shift_) - 1;
  const double step = -2.0 * std::numbers::pi / static_cast<double>(r_);
  auto root = [&](std::size_t p) {
    const double angle = step * static_cast<double>(p % r_);
    return Complex(std::cos(angle), std::sin(angle));
  };
  fine_.resize(mask_ + 1);
  for (std::size_t q = 0; q <= mask_; ++q) fine_[q] = root(q);
  coarse_.resize(((r_ - 1) >> shift_) + 1);
  for (std::size_t q = 0; q < coarse_.size(); ++q) coarse_[q] = root(q << shift_);
}

FourStepFft::FourStepFft(FftShape shape, int threads)
    : shape_(shape), threads_(std::max(threads, 1)), roots_m_(shape.m), roots_2m_(2 * shape.m) {
  GYRONOISE_EXPECTS(shape.m == shape.n1 * shape.n2 && shape.m >= 1);
  GYRONOISE_EXPECTS(is_5_smooth(shape.n1) && is_5_smooth(shape.n2));
}

void FourStepFft::forward(Complex* data, bool pre_twist) const {
  column_pass(data, true, pre_twist);
  row_pass(data, true);
}

void FourStepFft::inverse(Complex* data, bool post_twist) const {
  row_pass(data, false);
  column_pass(data, false, post_twist);
}

void FourStepFft::row_pass(Complex* data, bool forward) const {
  const std::size_t n1 = shape_.n1;
  if (n1 == 1) return;
  detail::parallel_ranges(shape_.n2, threads_, [&](std::size_t begin, std::size_t end, std::size_t) {
    Plans& fft = thread_plans();
    std::vector<Complex>& out = fft.row;
    out.resize(n1);
    for (std::size_t r = begin; r < end; ++r) {
      Complex* row = data + r * n1;
      fft.run(out.data(), row, n1, forward);
      std::copy(out.begin(), out.end(), row);
    }
  });
}

namespace {

/// The twiddles roots(offset_b + stride_b * row) of one column block, row by row: one
/// complex product per row, re-anchored on the exact table every kAnchorRows rows (the
/// running product then errs by <= kAnchorRows ulps, ~1e-14, against ~1e-16 for the table;
/// the table lookup per element costs ~20 % of the whole transform).
class BlockTwiddles {
 public:
  static constexpr std::size_t kAnchorRows = 32;
  BlockTwiddles(const RootsOfUnity& roots, std::size_t width, const std::size_t* offset, const std::size_t* stride)
      : roots_(roots), width_(width) {
    for (std::size_t b = 0; b < width; ++b) {
      offset_[b] = offset[b];
      stride_[b] = stride[b];
      step_[b] = roots(stride[b] % roots.order());
      current_[b] = roots(offset[b]);
    }
  }
  Complex operator[](std::size_t b) const { return current_[b]; }
  /// Moves to `row` (called with row = 1, 2, ... in order).
  void advance(std::size_t row) {
    if (row % kAnchorRows == 0) {
      for (std::size_t b = 0; b < width_; ++b) current_[b] = roots_(offset_[b] + stride_[b] * row);
    } else {
      for (std::size_t b = 0; b < width_; ++b) current_[b] = mul(current_[b], step_[b]);
    }
  }

 private:
  const RootsOfUnity& roots_;
  std::size_t width_;
  std::size_t offset_[kColumnBlock], stride_[kColumnBlock];
  Complex step_[kColumnBlock], current_[kColumnBlock];
};

}  // namespace

// Column transforms of the n2 x n1 row-major matrix, with the four-step twiddles
// exp(-+2 pi i j1 k2 / M) and the optional half-bin twist exp(-+i pi j / M) (applied to
// the input going forward and to the output going back, both in natural order).
void FourStepFft::column_pass(Complex* data, bool forward, bool twist) const {
  const std::size_t n1 = shape_.n1, n2 = shape_.n2;
  if (n2 == 1) {  // single transform: only the twist is left to do
    if (!twist) return;
    detail::parallel_ranges(n1, threads_, [&](std::size_t begin, std::size_t end, std::size_t) {
      for (std::size_t j = begin; j < end; ++j)
        data[j] = mul(data[j], forward ? roots_2m_(j) : std::conj(roots_2m_(j)));
    });
    return;
  }
  const std::size_t blocks = (n1 + kColumnBlock - 1) / kColumnBlock;
  detail::parallel_ranges(blocks, threads_, [&](std::size_t begin, std::size_t end, std::size_t) {
    Plans& fft = thread_plans();
    std::vector<Complex>& in = fft.in;
    std::vector<Complex>& out = fft.out;
    in.resize(kColumnBlock * n2);
    out.resize(kColumnBlock * n2);
    for (std::size_t block = begin; block < end; ++block) {
      const std::size_t c0 = block * kColumnBlock;
      const std::size_t width = std::min(kColumnBlock, n1 - c0);
      // Element (row, c0 + b): four-step twiddle index (c0 + b) row, twist index c0 + b + n1 row.
      std::size_t columns[kColumnBlock], zeros[kColumnBlock], rows[kColumnBlock];
      for (std::size_t b = 0; b < width; ++b) {
        columns[b] = c0 + b;
        zeros[b] = 0;
        rows[b] = n1;
      }
      const bool gather_twiddle = forward ? twist : true;
      const RootsOfUnity& gather_roots = forward ? roots_2m_ : roots_m_;
      BlockTwiddles g(gather_roots, width, forward ? columns : zeros, forward ? rows : columns);
      for (std::size_t row = 0; row < n2; ++row) {
        if (row > 0) g.advance(row);
        const Complex* src = data + row * n1 + c0;
        for (std::size_t b = 0; b < width; ++b) {
          Complex v = src[b];
          if (gather_twiddle) v = mul(v, forward ? g[b] : std::conj(g[b]));
          in[b * n2 + row] = v;
        }
      }
      for (std::size_t b = 0; b < width; ++b) fft.run(&out[b * n2], &in[b * n2], n2, forward);
      const bool scatter_twiddle = forward ? true : twist;
      const RootsOfUnity& scatter_roots = forward ? roots_m_ : roots_2m_;
      BlockTwiddles t(scatter_roots, width, forward ? zeros : columns, forward ? columns : rows);
      for (std::size_t row = 0; row < n2; ++row) {
        if (row > 0) t.advance(row);
        Complex* dst = data + row * n1 + c0;
        for (std::size_t b = 0; b < width; ++b) {
          Complex v = out[b * n2 + row];
          if (scatter_twiddle) v = mul(v, forward ? t[b] : std::conj(t[b]));
          dst[b] = v;
        }
      }
    }
  });
}

namespace {

/// The spectral product of two real L-point sequences held as M-point complex DFTs of
/// their sample pairs (z[m] = x[2m] + i x[2m+1]), for one pair of bins (k, partner):
/// unpack both, multiply, repack, scale. `w` is the bin's offset twiddle (exp(-2 pi i k/L)
/// for the even bins, exp(-i pi (2k+1)/L) for the odd ones); the partner's is -conj(w).
/// Reads both bins before writing either, so a bin that is its own partner works too.
inline void multiply_pair(Complex* z, const Complex* h, std::size_t pk, std::size_t pp, Complex w,
                          double scale) {
  auto unpack = [&](Complex zk, Complex zp, Complex& xk, Complex& xp) {
    const Complex e = 0.5 * (zk + std::conj(zp));
    const Complex o = -0.5 * times_i(zk - std::conj(zp));
    const Complex wo = mul(w, o);
    xk = e + wo;
    xp = std::conj(e - wo);
  };
  Complex xk, xp, hk, hp;
  unpack(z[pk], z[pp], xk, xp);
  unpack(h[pk], h[pp], hk, hp);
  const Complex yk = mul(xk, hk), yp = mul(xp, hp);
  const Complex e = 0.5 * (yk + std::conj(yp));
  const Complex o = mul(0.5 * (yk - std::conj(yp)), std::conj(w));
  z[pk] = scale * (e + times_i(o));
  z[pp] = scale * (std::conj(e) + times_i(std::conj(o)));
}

}  // namespace

CausalConvolver::CausalConvolver(std::size_t n, int threads, const FftShape* shape)
    : n_(n),
      threads_(std::max(threads, 1)),
      fft_(shape ? *shape : choose_fft_shape((n + 1) / 2), threads),
      roots_l_(2 * fft_.shape().m),
      roots_2l_(4 * fft_.shape().m) {
  GYRONOISE_EXPECTS(2 * fft_.shape().m >= n);
}

void CausalConvolver::load(LargeBuffer<Complex>& buffer, const Fill& fill) {
  const std::size_t m = fft_.shape().m;
  buffer.assign(m, Complex(0.0, 0.0));
  fill(std::span<double>(reinterpret_cast<double*>(buffer.data()), n_));
}

void CausalConvolver::run(const Fill& fill_x, const Fill& fill_h) {
  const FftShape& s = fft_.shape();
  const std::size_t n1 = s.n1, n2 = s.n2, m = s.m;
  // Each output is the mean of the two convolutions (1/2), and the inverse M-point DFT
  // is unscaled (1/M).
  const double scale = 0.5 / static_cast<double>(m);
  const Complex half_bin = roots_2l_(1);  // exp(-i pi / L)

  // x is drawn once and kept for the odd bins (work_a): a second fill_x would repeat
  // its generation (for flicker: n normal draws), and the peak stays three buffers.
  LargeBuffer<Complex> work_a, work_b;
  load(result_, fill_x);
  work_a = result_;
  // Even bins: the cyclic convolution, left in result_.
  fft_.forward(result_.data());
  load(work_b, fill_h);
  fft_.forward(work_b.data());
  // Bin k = r + n2 c sits at r * n1 + c; its partner M - k at row (n2 - r) % n2 and
  // column (n1 - c) % n1 for r = 0, n1 - 1 - c otherwise. Each pair is visited once.
  detail::parallel_ranges(n2 / 2 + 1, threads_, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t r = begin; r < end; ++r) {
      const std::size_t rp = (n2 - r) % n2;
      for (std::size_t c = 0; c < n1; ++c) {
        const std::size_t cp = r == 0 ? (n1 - c) % n1 : n1 - 1 - c;
        if (r == rp && c > cp) continue;
        multiply_pair(result_.data(), work_b.data(), r * n1 + c, rp * n1 + cp, roots_l_(r + n2 * c), scale);
      }
    }
  });
  fft_.inverse(result_.data());

  // Odd bins: the negacyclic convolution. Partner of k is M - 1 - k: row n2 - 1 - r,
  // column n1 - 1 - c.
  fft_.forward(work_a.data(), true);
  load(work_b, fill_h);
  fft_.forward(work_b.data(), true);
  detail::parallel_ranges((n2 + 1) / 2, threads_, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t r = begin; r < end; ++r) {
      const std::size_t rp = n2 - 1 - r;
      for (std::size_t c = 0; c < n1; ++c) {
        const std::size_t cp = n1 - 1 - c;
        if (r == rp && c > cp) continue;
        multiply_pair(work_a.data(), work_b.data(), r * n1 + c, rp * n1 + cp,
                      mul(roots_l_(r + n2 * c), half_bin), scale);
      }
    }
  });
  work_b = {};
  fft_.inverse(work_a.data(), true);

  double* out = reinterpret_cast<double*>(result_.data());
  const double* odd = reinterpret_cast<const double*>(work_a.data());
  for (std::size_t t = 0; t < n_; ++t) out[t] += odd[t];
}

std::span<const double> CausalConvolver::result() const {
  return {reinterpret_cast<const double*>(result_.data()), result_.empty() ? 0 : n_};
}
std::span<double> CausalConvolver::result() {
  return {reinterpret_cast<double*>(result_.data()), result_.empty() ? 0 : n_};
}

std::vector<double> causal_convolution(std::span<const double> x, std::span<const double> h, int threads) {
  GYRONOISE_EXPECTS(x.size() == h.size());
  CausalConvolver conv(x.size(), threads);
  conv.run([&](std::span<double> d) { std::copy(x.begin(), x.end(), d.begin()); },
           [&](std::span<double> d) { std::copy(h.begin(), h.end(), d.begin()); });
  const auto r = conv.result();
  return {r.begin(), r.end()};
}

std::vector<double> causal_convolution_reference(std::span<const double> x, std::span<const double> h) {
  GYRONOISE_EXPECTS(x.size() == h.size());
  const std::size_t n = x.size();
  if (n == 0) return {};
  const std::size_t padded = 2 * n;
  std::vector<double> a(padded, 0.0), b(padded, 0.0);
  std::copy(x.begin(), x.end(), a.begin());
  std::copy(h.begin(), h.end(), b.begin());
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  std::vector<Complex> fa, fb;
  fft.fwd(fa, a);
  fft.fwd(fb, b);
  for (std::size_t k = 0; k < fa.size(); ++k) fa[k] *= fb[k];
  fft.inv(a, fa);  // scaled by 1 / (2n)
  a.resize(n);
  return a;
}

}  // namespace gyronoise::simulator
