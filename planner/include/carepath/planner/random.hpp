// Reproducible random streams for simulation: every episode draws from its own counter-based Philox4x32-10
// stream (Random123), keyed by (seed, level, episode) alone, so results do not depend on threads or shards.
#pragma once

#include <Random123/philox.h>

#include <array>
#include <cmath>
#include <cstdint>

namespace carepath::planner {

/// A source of uniform numbers in [0, 1); what the executive draws from. Tests script their own.
class UniformSource {
 public:
  virtual ~UniformSource() = default;
  virtual double next() noexcept = 0;
};

/// The integer key of an uncertainty level in a stream: the level rounded to 1e-6 (levels closer than
/// that share streams).
[[nodiscard]] inline std::uint32_t level_key(double uncertainty) noexcept {
  return static_cast<std::uint32_t>(std::llround(uncertainty * 1e6));
}

/// The stream of one episode: Philox4x32-10 with key (seed low, seed high) and counter
/// (block, episode low, episode high, level key); each block gives two 53-bit uniforms, as CPython's
/// random() builds one from two 32-bit words (a >> 5, b >> 6). No allocation; copying restarts nothing.
class PhiloxStream final : public UniformSource {
 public:
  PhiloxStream(std::uint64_t seed, double uncertainty, std::uint64_t episode) noexcept
      : key_{{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)}},
        episode_(episode),
        level_(level_key(uncertainty)) {}

  double next() noexcept override {
    if (used_ == 2) refill();
    const std::uint32_t a = block_[2 * used_] >> 5;
    const std::uint32_t b = block_[2 * used_ + 1] >> 6;
    ++used_;
    return (static_cast<double>(a) * 67108864.0 + static_cast<double>(b)) * (1.0 / 9007199254740992.0);
  }

  /// Uniforms drawn so far.
  [[nodiscard]] std::uint64_t draws() const noexcept { return 2 * block_index_ - (2 - used_); }

 private:
  using Philox = r123::Philox4x32;
  void refill() noexcept {
    const Philox::ctr_type counter{{static_cast<std::uint32_t>(block_index_), static_cast<std::uint32_t>(episode_),
                                    static_cast<std::uint32_t>(episode_ >> 32), level_}};
    const Philox::ctr_type out = Philox{}(counter, key_);
    for (int i = 0; i < 4; ++i) block_[static_cast<std::size_t>(i)] = out.v[i];
    ++block_index_;
    used_ = 0;
  }
  Philox::key_type key_;
  std::uint64_t episode_;
  std::uint32_t level_;
  std::uint64_t block_index_ = 0;
  std::array<std::uint32_t, 4> block_{};
  unsigned used_ = 2;
};

/// floor(u * n) clamped to n - 1: a uniform index in [0, n) from a uniform in [0, 1).
[[nodiscard]] inline std::size_t uniform_index(double u, std::size_t n) noexcept {
  const auto k = static_cast<std::size_t>(u * static_cast<double>(n));
  return k < n ? k : n - 1;
}

}  // namespace carepath::planner
