#include "sges/loop/callbacks.h"

#include "sges/loop/loop.h"

namespace sges {

std::optional<Stop> IterationCallback::OnIteration(const Loop& loop) {
  if (fn_(loop.result().history.back(), loop.strategy())) return std::nullopt;
  return Stop{Termination::kUserStopped, ""};
}

std::optional<Stop> Checkpointer::OnIteration(const Loop& loop) {
  if (every_ > 0 && loop.result().history.back().iteration % every_ == 0)
    fn_(loop.RefreshedResult(), loop.strategy());
  return std::nullopt;
}

void Checkpointer::OnEnd(const Loop& loop) { fn_(loop.result(), loop.strategy()); }

}  // namespace sges
