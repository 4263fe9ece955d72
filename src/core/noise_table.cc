#include "sges/core/noise_table.h"

#include <sys/mman.h>

#include <algorithm>
#include <bit>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

#include "sges/core/rng.h"

namespace sges {

std::int64_t NoiseTable::SizeFor(int n) {
  const auto wanted = std::bit_ceil(static_cast<std::uint64_t>(std::max(n, 1)) * 1024);
  const auto size = std::clamp<std::int64_t>(static_cast<std::int64_t>(wanted), kSmallestDefault, kLargeSize);
  return std::max<std::int64_t>(size,
                                static_cast<std::int64_t>(std::bit_ceil(2 * static_cast<std::uint64_t>(n))));
}

void NoiseTable::Unmap::operator()(double* p) const { ::munmap(p, bytes); }

NoiseTable::NoiseTable(std::uint64_t seed, std::int64_t size, int threads)
    : seed_(seed), data_(nullptr, {0}) {
  if (size < 1) throw std::invalid_argument("NoiseTable: size (" + std::to_string(size) + ") must be >= 1");
  const std::int64_t blocks = (size + kBlockSize - 1) / kBlockSize;
  size_ = blocks * kBlockSize;
  // Anonymous memory with transparent huge pages: first-touch page faults dominate the build otherwise
  // (measured here: 28 ns per entry with 4 KiB pages against 6.5 ns for the generation itself).
  constexpr std::size_t kHuge = std::size_t{2} << 20;
  const std::size_t bytes = (static_cast<std::size_t>(size_) * sizeof(double) + kHuge - 1) / kHuge * kHuge;
  void* p = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
  ::madvise(p, bytes, MADV_HUGEPAGE);
  data_ = std::unique_ptr<double[], Unmap>(static_cast<double*>(p), Unmap{bytes});
  double* out = data_.get();
  auto fill = [&](std::int64_t first, std::int64_t stride) {
    for (std::int64_t b = first; b < blocks; b += stride) {
      Rng rng(seed, RngDomain::kNoiseTable, static_cast<std::uint64_t>(b));
      rng.FillNormal(std::span<double>(out + b * kBlockSize, kBlockSize));
    }
  };
  // At most one worker per block, and never thousands of threads for a caller's huge count (the table is
  // the same on any number of workers).
  constexpr std::int64_t kMaxWorkers = 256;
  const int workers = static_cast<int>(std::clamp<std::int64_t>(threads, 1, std::min(blocks, kMaxWorkers)));
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(fill, w, workers);
  fill(0, workers);
  for (std::thread& t : pool) t.join();
}

std::shared_ptr<const NoiseTable> NoiseTable::Shared(std::uint64_t seed, std::int64_t size, int threads) {
  static std::mutex mutex;
  static std::map<std::pair<std::uint64_t, std::int64_t>, std::weak_ptr<const NoiseTable>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[{seed, size}];
  if (auto table = slot.lock()) return table;
  auto table = std::make_shared<const NoiseTable>(seed, size, threads);
  slot = table;
  return table;
}

}  // namespace sges
