// Counter-based random numbers: every draw is a pure function of (seed, domain, a, b, position).
#pragma once

#include <cstdint>
#include <span>

namespace sges {

/// Independent uses of one run seed; each domain is its own family of streams.
enum class RngDomain : std::uint64_t {
  kDirection = 1,     // a = iteration, b = direction index
  kNoiseTable = 2,    // a = block index of the shared noise table
  kInitialPoint = 3,  // the run's starting point
  kVariance = 4,      // repeated estimates for the variance probe (a = iteration, b = repeat)
  kEnvReset = 5,      // environment reset noise (a = iteration, b = episode key)
  kStrategy = 6,      // strategies that draw outside of directions (CMA-ES)
  kRestart = 7,       // restart strategies (a = restart index, b = which draw: seed, regime, start)
  kUser = 100,        // first value free for user code
};

/// A stream of random numbers from Philox4x64-10 keyed by (seed, domain), counter (a, b, block).
///
/// Two Rng objects built from the same five numbers produce the same sequence on every platform that
/// has the same libm (the normal transform calls std::log and std::sqrt). Nothing is global.
class Rng {
 public:
  /// Opens the stream (seed, domain, a, b) at its first number.
  Rng(std::uint64_t seed, RngDomain domain, std::uint64_t a = 0, std::uint64_t b = 0);

  /// Returns 64 uniformly distributed bits.
  std::uint64_t NextU64() {
    if (pos_ == len_) Refill(1);
    return buf_[pos_++];
  }
  /// Returns a uniform double in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }
  /// Returns a uniform integer in [0, n); n must be positive.
  std::uint64_t Below(std::uint64_t n);
  /// Returns a standard normal deviate (128-layer ziggurat, written here for portability and speed).
  double Normal();
  /// Fills out with independent standard normal deviates.
  void FillNormal(std::span<double> out);

 private:
  // Computes the next blocks Philox blocks (4 numbers each) into buf_. The stream of numbers is the
  // same whatever the block counts, so bulk refills only change speed.
  void Refill(int blocks);

  static constexpr int kMaxBlocks = 16;
  std::uint64_t key_[2];
  std::uint64_t ctr_[4];
  std::uint64_t buf_[4 * kMaxBlocks];
  int pos_ = 0;
  int len_ = 0;
};

}  // namespace sges
