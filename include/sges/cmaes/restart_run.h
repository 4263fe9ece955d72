// One run of a restart strategy as its log records it, and the log as the CSV file beside a run's history.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace sges {

/// Which regime a run of a restart strategy belongs to.
enum class RestartRegime {
  kFirst,  ///< The first run: the options' population and sigma0.
  kLarge,  ///< IPOP, and BIPOP's large-population regime: the population grown by the factor.
  kSmall,  ///< BIPOP's small-population regime: a drawn population and sigma0, its own budget.
};

/// Returns "first", "large" or "small"; "invalid RestartRegime (n)" for n outside them.
std::string ToString(RestartRegime regime);

/// One run of a restart strategy. The history rows from iteration first_iteration up to the next run's
/// first_iteration (= first_iteration + iterations), that one excluded, belong to it: its first row is its
/// starting point, as row 0 is a run's, and the row after its last Tell is the next run's starting point.
struct RestartRun {
  int restart = 0;                               ///< 0 for the first run, r for the r-th restart.
  RestartRegime regime = RestartRegime::kFirst;  ///< Its regime.
  int population = 0;                            ///< lambda.
  double sigma0 = 0.0;                           ///< Its initial step size.
  std::int64_t first_iteration = 0;              ///< The strategy's iterations before it started.
  std::int64_t iterations = 0;                   ///< Iterations it has done.
  std::int64_t evaluations = 0;                  ///< Evaluations it has spent: population * iterations.
  std::int64_t max_evaluations = 0;  ///< Its own budget (BIPOP's small regime); 0: none but the run's.
  std::string stop;                  ///< The rule that ended it ("" while it runs).
};

/// The header line of RestartRunsCsv (without newline):
/// restart,regime,population,sigma0,first_iteration,iterations,evaluations,max_evaluations,stop.
const char* RestartRunsCsvHeader();
/// Returns the header and one line per run (stop quoted, as it may hold commas), every double exact.
std::string RestartRunsCsv(const std::vector<RestartRun>& runs);

}  // namespace sges
