// The causal dyadic wavelet transform of Mallat & Zhong (1992) as Bahoura et al. (1997) and
// Martinez et al. (2004) use it for ECG delineation: the "a trous" algorithm with the
// quadratic spline wavelet,
//   H(w) = e^{jw/2} cos^3(w/2)   ->  h = [1, 3, 3, 1] / 8    (smoothing)
//   G(w) = 4j e^{jw/2} sin(w/2)  ->  g = [2, -2]             (derivative)
// At scale 2^j the filters are the level-1 filters with 2^(j-1) - 1 zeros between taps:
//   W_{2^j} x = g_j * (h_{j-1} * ... * h_1 * x).
// W_{2^j} is the derivative of the signal smoothed at scale 2^j: a wave's peak is a zero
// crossing between a pair of modulus maxima of opposite sign. Streaming: one input sample in,
// the five scales out, each delayed by DelaySamples(j).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

namespace beatsync::ecg {

constexpr int kScales = 5;

class DyadicWaveletTransform {
 public:
  DyadicWaveletTransform();
  // Pushes one sample; returns W_{2^1}..W_{2^5} for this sample time (index 0 = scale 2^1).
  std::array<double, kScales> Push(double x);
  // Group delay of scale 2^j (j = 1..5), in samples: 1.5 (2^(j-1) - 1) for the smoothing
  // cascade + 0.5 * 2^(j-1) for the difference, so W[n] describes the signal at n - delay.
  static double DelaySamples(int j);
  void Reset();
  // As if the signal had been constant at x forever: no start-up step from zero (an ECG's DC
  // offset, e.g. nstdb's -5 mV, would otherwise look like a giant QRS).
  void Prime(double x);

 private:
  // A delay line per level for the smoothing cascade (the input of each level).
  std::array<std::vector<double>, kScales> line_;
  std::array<std::size_t, kScales> pos_{};
};

// The modulus maxima of one scale, streaming: a coefficient is a maximum when its magnitude is
// at least its predecessor's and above its successor's (and it is not zero), so each is known
// one sample late.
class ModulusMaximumTracker {
 public:
  // Pushes this sample's coefficient; returns the previous sample's, if that was a maximum.
  std::optional<double> Push(double w) {
    ++n_;
    std::optional<double> maximum;
    if (n_ >= 3 && std::fabs(prev1_) >= std::fabs(prev2_) && std::fabs(prev1_) > std::fabs(w) && prev1_ != 0.0)
      maximum = prev1_;
    prev2_ = prev1_;
    prev1_ = w;
    return maximum;
  }

 private:
  std::size_t n_ = 0;
  double prev2_ = 0, prev1_ = 0;
};

// Linear interpolation of a sampled signal onto a fixed-rate grid that starts at the first
// sample: emit(x, t) for every grid point up to the newest sample (the first sample is itself
// the first grid point). The detector runs at 250 Hz whatever the input rate.
class LinearResampler {
 public:
  explicit LinearResampler(double rate_hz) : dt_(1.0 / rate_hz) {}
  template <typename Emit>
  void Push(double value, double t_s, Emit&& emit) {
    if (!prev_t_) {
      next_t_ = t_s;
      emit(value, next_t_);
      next_t_ += dt_;
    } else {
      while (next_t_ <= t_s) {
        const double f = (t_s > *prev_t_) ? (next_t_ - *prev_t_) / (t_s - *prev_t_) : 1.0;
        emit(*prev_x_ + (value - *prev_x_) * std::clamp(f, 0.0, 1.0), next_t_);
        next_t_ += dt_;
      }
    }
    prev_t_ = t_s;
    prev_x_ = value;
  }

 private:
  double dt_;
  std::optional<double> prev_t_, prev_x_;
  double next_t_ = 0;
};

}  // namespace beatsync::ecg
