#include "sges/session/seed.h"

#include <random>

namespace sges {

std::uint64_t DrawSeed(std::optional<std::uint64_t> given, const OutputRank& ranks) {
  if (given) return *given;
  std::random_device rd;
  return ranks.agree_number((static_cast<std::uint64_t>(rd()) << 32) ^ rd());
}

}  // namespace sges
