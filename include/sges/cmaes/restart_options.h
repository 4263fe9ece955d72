// Options of the CMA-ES restart strategies (IPOP and BIPOP): which one, how many restarts, how they grow.
#pragma once

#include <string>

#include "sges/core/options_description.h"

namespace sges {

/// Which restart strategy a CMA-ES run uses.
enum class RestartKind {
  kNone,   ///< One run, as without restarts (the default).
  kIpop,   ///< IPOP (Auger & Hansen 2005): each restart multiplies the population by increase_factor.
  kBipop,  ///< BIPOP (Hansen 2009): large-population restarts as IPOP interlaced with small-population ones.
};

/// Returns "none", "ipop" or "bipop"; "invalid RestartKind (n)" for n outside them.
std::string ToString(RestartKind kind);

/// How a CMA-ES run restarts once its stop rules fire (RestartingCmaes); all but restarts need one.
struct RestartOptions {
  RestartKind restarts = RestartKind::kNone;  ///< none, ipop or bipop.
  int max_restarts = 0;          ///< Restarts at most (both regimes); 0: until the budget is spent.
  double increase_factor = 2.0;  ///< Population factor per large-population restart, > 1.
  /// Restarts start at x0 + U[-spread, spread]^n, a new point each; 0: at x0 (pycma's default).
  double spread = 0.0;

  /// Returns the description of the fields: keys, docs, defaults and checks.
  static const OptionsDescription<RestartOptions>& Description();
  /// Returns true if usable; otherwise writes the offending field and its value to why (a field other than
  /// restarts set away from its default while restarts is none is refused: it would do nothing).
  bool IsValid(Refusal* why = nullptr) const;
};

}  // namespace sges
