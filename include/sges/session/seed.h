// A run's seed: the one given, or one drawn from the system's entropy.
#pragma once

#include <cstdint>
#include <optional>

#include "sges/session/output_rank.h"

namespace sges {

/// Returns given if set, else a seed drawn from std::random_device on the output process, the same on every
/// process (collective through ranks).
std::uint64_t DrawSeed(std::optional<std::uint64_t> given, const OutputRank& ranks = {});

}  // namespace sges
