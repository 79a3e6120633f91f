// The one random number generator the host owns and passes down (no global RNG, no time seeds).
#pragma once

#include <cstdint>
#include <string_view>

namespace mops {

/// A small, fast, fully specified generator (xoshiro256**, seeded through SplitMix64), so the same
/// seed gives the same numbers on every platform and standard library.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0);

  /// An independent generator for a named consumer ("optimizer", "attempt/2", …). Deriving does
  /// not advance this generator, so adding a consumer never changes the others' numbers.
  Rng Derive(std::string_view stream) const;
  /// Same as Derive for a numbered stream.
  Rng Derive(std::uint64_t stream) const;

  std::uint64_t seed() const { return seed_; }

  /// Uniform 64-bit integer.
  std::uint64_t NextU64();
  /// Uniform in [0, 1).
  double Uniform();
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi);
  /// Uniform integer in [lo, hi] (inclusive).
  std::int64_t UniformInt(std::int64_t lo, std::int64_t hi);
  /// Standard normal (Marsaglia's polar method; the second value of each pair is kept for the
  /// next call, and copied with the generator).
  double Normal();

 private:
  std::uint64_t seed_;
  std::uint64_t s_[4];
  double spare_ = 0;
  bool has_spare_ = false;
};

}  // namespace mops
