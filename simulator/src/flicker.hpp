#pragma once
// Flicker (1/f) rate noise, the bias-instability term B. Both generators produce UNIT
// flicker: white input of variance Qd = 1; the caller scales by B (Qd = B^2 gives the
// (0.66428 B)^2 plateau at any sample rate, see expected.hpp).
//
// Exact: Kasdin & Walter, "Discrete simulation of power law noise", IEEE FCS 1992:
// y = h * w with h[0] = 1, h[k] = h[k-1] (k - 1 + alpha/2) / k, alpha = 1, i.e. the taps
// of (1 - z^-1)^(-1/2), applied as a linear convolution over the whole record (all n
// taps, no truncation) by CausalConvolver. The filter starts from rest, which lowers
// E[OAVAR] below the stationary-increment form by at most 0.77 % (0.38 % in ADEV) at
// m <= N/8 and 1.9 % (0.93 %) at m = N/4 (the departure scales with m/N; N = 2^12 ..
// 2^24 in tests/simulator/test_flicker.cpp). The truth includes it: each segment's
// expected ADEV is the exact E[OAVAR] of its stretch of the record
// (kasdin_flicker_record_oavar_unit, expected.hpp).
//
// Streaming (StreamingFlicker): the bank of AR(1) sections of flicker_design.hpp.
#include <cstddef>
#include <span>
#include <vector>

#include "fft.hpp"
#include "gyronoise/simulator/flicker_design.hpp"
#include "random.hpp"

namespace gyronoise::simulator {

/// h[k] of (1 - z^-1)^(-1/2) for k = 0 .. out.size() - 1.
void kasdin_taps(std::span<double> out);

/// n samples of exact unit flicker; consumes n normals from `white` (the same ones, in
/// order, whatever `threads`). Holds ~n doubles; ~3n at the peak of construction.
class ExactFlicker {
 public:
  ExactFlicker(std::size_t n, NormalSource& white, int threads = 1);
  std::span<const double> samples() const { return conv_.result(); }
  std::size_t size() const { return conv_.size(); }

 private:
  CausalConvolver conv_;
};

/// The streaming generator: any number of samples, chunk by chunk, O(sections) memory.
/// The same white stream and the same total count give the same samples however the
/// record is chunked.
class StreamingFlicker {
 public:
  /// Draws the initial state from its stationary distribution (sections() normals).
  StreamingFlicker(const StreamingFlickerDesign& design, NormalSource white);
  /// The next out.size() samples of unit flicker.
  void generate(std::span<double> out);
  std::size_t sections() const { return design_.poles.size(); }

 private:
  StreamingFlickerDesign design_;
  NormalSource white_;
  // Sections padded to a multiple of 4 (padding: pole 0, gain 0) and summed in four
  // fixed lanes, so that the compiler can vectorise and the order is still fixed.
  std::vector<double> pole_, gain_, state_;
};

}  // namespace gyronoise::simulator
