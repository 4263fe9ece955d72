// A shared table of standard normal deviates from which directions are read as slices.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace sges {

/// A read-only block of standard normal deviates built from a seed, as OpenAI-ES and ARS use.
///
/// Entry i is a pure function of (seed, i): the table is built in blocks of kBlockSize entries, block b
/// from Rng(seed, kNoiseTable, b), so building it on any number of threads gives the same bits.
class NoiseTable {
 public:
  /// Entries per independently generated block.
  static constexpr std::int64_t kBlockSize = 1 << 16;
  /// The fewest entries SizeFor gives (2^20 doubles, 8 MiB, about 7 ms to build on one core).
  static constexpr std::int64_t kSmallestDefault = std::int64_t{1} << 20;
  /// The most entries SizeFor gives below n = 2^23 (2^24 doubles, 128 MiB); the RL presets' and the paper
  /// study's size.
  static constexpr std::int64_t kLargeSize = std::int64_t{1} << 24;

  /// Returns the size a problem of dimension n needs: 1024 n rounded up to a power of two, kept within
  /// [kSmallestDefault, kLargeSize], and never below 2 n. An iteration's directions are consecutive slices
  /// from a uniform random start, so the table holds about 1000 of them without overlap, and slices at
  /// different offsets are uncorrelated: a larger table buys no better directions.
  static std::int64_t SizeFor(int n);

  /// Builds a table of size entries (rounded up to whole blocks) on the given number of threads.
  NoiseTable(std::uint64_t seed, std::int64_t size, int threads = 1);

  /// Returns a table shared by every caller that asks for the same (seed, size) while one is alive.
  static std::shared_ptr<const NoiseTable> Shared(std::uint64_t seed, std::int64_t size, int threads = 1);

  /// Returns the seed the table was built from.
  std::uint64_t seed() const { return seed_; }
  /// Returns the number of entries.
  std::int64_t size() const { return size_; }
  /// Returns a pointer to entry offset; the caller reads at most size() - offset entries.
  const double* data(std::int64_t offset = 0) const { return data_.get() + offset; }

 private:
  struct Unmap {
    std::size_t bytes;
    void operator()(double* p) const;
  };
  std::uint64_t seed_;
  std::int64_t size_;
  std::unique_ptr<double[], Unmap> data_;
};

}  // namespace sges
