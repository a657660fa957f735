#include "tandem/interaction/fft_instability_index.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

namespace tandem::interaction {

FftInstabilityIndex::FftInstabilityIndex(const FftIndexParams& p) : p_(p), n_(p.window_samples) {
  validate_params(p_, "FftIndexParams");
  if ((n_ & (n_ - 1)) != 0)
    throw ConfigError("FftIndexParams", "window_samples", std::to_string(n_), "a power of two");
  const double nyquist = 0.5 / p_.sample_period;
  if (!(p_.crossover_hz < nyquist))
    throw ConfigError("FftIndexParams", "crossover_hz", fmt::format("{:g}", p_.crossover_hz),
                      fmt::format("below the Nyquist frequency {:g} Hz", nyquist));
  const double df = 1.0 / (n_ * p_.sample_period);
  first_bin_ = std::max(1, static_cast<int>(std::ceil(p_.crossover_hz / df - 1e-9)));
  buffer_.assign(static_cast<std::size_t>(n_ * p_.channels), 0.0);
  taper_.resize(static_cast<std::size_t>(n_));
  for (int i = 0; i < n_; ++i) {
    taper_[static_cast<std::size_t>(i)] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * i / n_);
    taper_sum_ += taper_[static_cast<std::size_t>(i)];
  }
  twiddle_.resize(static_cast<std::size_t>(n_ / 2));
  for (int k = 0; k < n_ / 2; ++k)
    twiddle_[static_cast<std::size_t>(k)] = std::polar(1.0, -2.0 * std::numbers::pi * k / n_);
  work_.resize(static_cast<std::size_t>(n_));
  bit_reverse_.resize(static_cast<std::size_t>(n_));
  int bits = 0;
  while ((1 << bits) < n_) ++bits;
  for (int i = 0; i < n_; ++i) {
    int r = 0;
    for (int b = 0; b < bits; ++b)
      if (i & (1 << b)) r |= 1 << (bits - 1 - b);
    bit_reverse_[static_cast<std::size_t>(i)] = r;
  }
}

void FftInstabilityIndex::reset() noexcept {
  std::fill(buffer_.begin(), buffer_.end(), 0.0);
  head_ = filled_ = 0;
  index_.setZero();
  added_.setZero();
}

double FftInstabilityIndex::bin_frequency(int k) const noexcept { return k / (n_ * p_.sample_period); }

void FftInstabilityIndex::fft() noexcept {
  // Iterative radix-2 Cooley-Tukey on a bit-reversed copy (work_ already holds it).
  for (int len = 2; len <= n_; len <<= 1) {
    const int half = len / 2, stride = n_ / len;
    for (int i = 0; i < n_; i += len)
      for (int k = 0; k < half; ++k) {
        const auto w = twiddle_[static_cast<std::size_t>(k * stride)];
        auto& a = work_[static_cast<std::size_t>(i + k)];
        auto& b = work_[static_cast<std::size_t>(i + k + half)];
        // Written out: std::complex's operator* checks for NaN/Inf (C99 Annex G), 5x slower.
        const std::complex<double> t(w.real() * b.real() - w.imag() * b.imag(),
                                     w.real() * b.imag() + w.imag() * b.real());
        b = a - t;
        a += t;
      }
  }
}

double FftInstabilityIndex::channel_index(int c) noexcept {
  const double* ring = buffer_.data() + static_cast<std::size_t>(c) * static_cast<std::size_t>(n_);
  const int start = filled_ < n_ ? 0 : head_;
  double mean = 0.0;
  for (int i = 0; i < n_; ++i) mean += ring[i];
  mean /= n_;
  const int mask = n_ - 1;  // n_ is a power of two
  for (int i = 0; i < n_; ++i) {
    const double x = (ring[(start + i) & mask] - mean) * taper_[static_cast<std::size_t>(i)];
    work_[static_cast<std::size_t>(bit_reverse_[static_cast<std::size_t>(i)])] = {x, 0.0};
  }
  fft();
  // One-sided amplitude of bin k: 2 |X_k| / Σ w; the RMS of a sinusoid of amplitude A is A/√2.
  double power = 0.0;  // Σ ½ a_k², a_k = 2 |X_k| / Σ w (std::norm: no hypot needed for a square)
  for (int k = first_bin_; k < n_ / 2; ++k) power += 2.0 * std::norm(work_[static_cast<std::size_t>(k)]);
  power /= taper_sum_ * taper_sum_;
  // The Hann taper spreads a line over ~1.5 bins of equivalent noise bandwidth: correct it so
  // a pure sinusoid of amplitude A reads A/√2.
  return std::sqrt(power / 1.5);
}

Status FftInstabilityIndex::update(const Vec6& force, Vec6& index, Vec6& added_inertia) noexcept {
  if (!force.head(p_.channels).allFinite()) {
    index = index_;
    added_inertia = added_;
    return Status::invalid_input;
  }
  for (int c = 0; c < p_.channels; ++c) buffer_[static_cast<std::size_t>(c * n_ + head_)] = force[c];
  head_ = (head_ + 1) % n_;
  filled_ = std::min(filled_ + 1, n_);
  for (int c = 0; c < p_.channels; ++c) {
    const double raw = filled_ == n_ ? channel_index(c) : 0.0;  // a full window first
    index_[c] = std::max(raw, p_.decay * index_[c]);
    added_[c] = p_.inertia_gain * std::max(0.0, index_[c] - p_.dead_band);
  }
  index = index_;
  added_inertia = added_;
  return Status::ok;
}

}  // namespace tandem::interaction
