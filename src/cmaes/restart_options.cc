#include "sges/cmaes/restart_options.h"

#include "core/enum_names.h"
#include "core/validation.h"
#include "sges/core/format.h"

namespace sges {
namespace {
const internal::EnumNames<RestartKind> kRestartKinds{
    "RestartKind",
    {{RestartKind::kNone, "none"}, {RestartKind::kIpop, "ipop"}, {RestartKind::kBipop, "bipop"}}};
}  // namespace

std::string ToString(RestartKind kind) { return kRestartKinds.Name(kind); }

const OptionsDescription<RestartOptions>& RestartOptions::Description() {
  using O = RestartOptions;
  static const auto d =
      OptionsDescription<O>("RestartOptions")
          .AddChoice(&O::restarts, "restarts", "restarts",
                     "CMA-ES restarts on its stop rules: none, ipop (population x factor each) or bipop",
                     kRestartKinds.type, kRestartKinds.values)
          .Add(&O::max_restarts, "max_restarts", "max-restarts", "CMA-ES restarts at most (both regimes)",
               NumberRange::AtLeast(1).Or(0, "until the budget is spent"))
          .Add(&O::increase_factor, "increase_factor", "restart-factor",
               "CMA-ES restarts: population factor per large-population restart", NumberRange::Above(1))
          .Add(&O::spread, "spread", "restart-spread", "CMA-ES restarts start at x0 + U[-s, s]^n (0: at x0)",
               NumberRange::AtLeast(0));
  return d;
}

bool RestartOptions::IsValid(Refusal* why) const {
  const auto fail = internal::Refuser(why, Description());
  if (Refusal r = Description().Check(*this)) return fail(std::move(r));
  if (restarts == RestartKind::kNone) {
    const RestartOptions defaults;
    const char* needs = "has no effect with restarts = none (give restarts = ipop or bipop)";
    if (max_restarts != defaults.max_restarts) return fail("max_restarts", Str(max_restarts), needs);
    if (increase_factor != defaults.increase_factor)
      return fail("increase_factor", Str(increase_factor), needs);
    if (spread != defaults.spread) return fail("spread", Str(spread), needs);
  }
  return true;
}

}  // namespace sges
