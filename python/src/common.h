// Helpers shared by the parts of the Python module: option values from keyword arguments, strategies built
// by name as `sges run` builds them, results and histories as Python objects.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sges/core/noise_table.h"
#include "sges/core/options_description.h"
#include "sges/loop/run_result.h"
#include "sges/strategy.h"
#include "sges/strategy_registry.h"

namespace sges::python {

namespace py = pybind11;

/// A C-contiguous float64 array, converted from any array-like (a copy only if it is not one already).
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// Returns the Python keyword of an option key: '-' becomes '_' ("alpha-max" -> "alpha_max").
std::string Keyword(const std::string& key);
/// Returns the option key of a Python keyword: '_' becomes '-'.
std::string KeyOf(const std::string& keyword);

/// Returns a Python value (bool, int, float, str or a numpy scalar of those) as an option value; throws
/// py::type_error naming keyword for anything else.
OptionValue ToOptionValue(py::handle value, const std::string& keyword);
/// Returns an option value as a Python object.
py::object FromOptionValue(const OptionValue& value);

/// One algorithm as Python names it.
struct Algorithm {
  std::string name;         ///< The registry name ("sges", "es", "ges", "asebo", "cmaes", "sep-cmaes").
  std::string class_name;   ///< The Python class ("SGES").
  std::string description;  ///< One line for docstrings.
  std::vector<OptionField> fields;  ///< Its options' fields, from their description.
  bool cma = false;                 ///< CMA-ES or sep-CMA-ES (also takes pop, for lambda = 2 pop).
};

/// Returns every algorithm, in the order of `sges list`.
const std::vector<Algorithm>& Algorithms();
/// Returns the algorithm named name (registry name, or the class name in any case); throws py::value_error.
const Algorithm& AlgorithmNamed(const std::string& name);

/// What a strategy is built from: the algorithm, the seed, the dimension and the option values by key.
using Settings = StrategySettings;

/// Returns the option values in kwargs by key; throws py::type_error ("who() got an unexpected keyword
/// argument 'x'") for a keyword the algorithm has no option for, and for a value of the wrong type.
std::map<std::string, OptionValue> ValuesFromKwargs(const Algorithm& algo, const py::dict& kwargs,
                                                    const std::string& who);

/// Warns (UserWarning), as pycma does, if x0 lies outside the bounds that values give (keys "lower" and
/// "upper"): the strategy starts from its projection onto the box. Silent if the bounds are refused (Build
/// refuses them); throws py::error_already_set if warnings are errors.
void WarnIfStartOutside(const std::map<std::string, OptionValue>& values, const Eigen::VectorXd& x0,
                        const std::string& who);

/// Returns a seed drawn from the system's entropy, as `sges run` draws one without --seed.
std::uint64_t DrawSeed();
/// Returns the seed in values, checked, and removes it; a drawn one if values has none.
std::uint64_t TakeSeed(std::map<std::string, OptionValue>* values, const std::string& who);

/// A strategy with the options it was built with.
struct BuiltStrategy {
  std::unique_ptr<Strategy> strategy;       ///< The strategy.
  nlohmann::json options;                   ///< Every option by key, as `sges run` records them.
  std::shared_ptr<const NoiseTable> table;  ///< Its noise table (ES family), kept alive with it.
};

/// Builds the strategy settings describe at x0 through the library's registry (sges/strategy_registry.h),
/// as `sges run` does, with its noise table. A refused value raises ValueError naming the keyword and the
/// value (who names the caller).
BuiltStrategy Build(const Settings& settings, Eigen::VectorXd x0, const std::string& who);

/// Runs fn, turning the library's refusals into Python exceptions: OptionError into ValueError naming the
/// keyword and the value, std::invalid_argument into ValueError.
template <class Fn>
auto Refusing(const std::string& who, Fn&& fn) -> decltype(fn());

/// Raises ValueError for an OptionError: "who: keyword=value is refused: reason".
[[noreturn]] void RaiseRefusal(const OptionError& e, const std::string& who);

template <class Fn>
auto Refusing(const std::string& who, Fn&& fn) -> decltype(fn()) {
  try {
    return fn();
  } catch (const OptionError& e) {
    RaiseRefusal(e, who);
  } catch (const NonFiniteUpdate& e) {
    throw py::value_error(who + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw py::value_error(who + ": " + e.what());
  }
}

/// Returns a 1-D float64 copy of v.
py::array_t<double> ToArray(const Eigen::VectorXd& v);
/// Returns a 1-D array as an Eigen vector (a copy); throws py::value_error unless it is 1-D (of size n when
/// n >= 0), naming what.
Eigen::VectorXd ToVector(py::handle array, const std::string& what, int n = -1);

/// Returns the history as a dict of numpy arrays with the columns of `sges run`'s history.csv.
py::dict HistoryDict(const std::vector<IterationRecord>& history);
/// Reads what HistoryDict wrote.
std::vector<IterationRecord> HistoryFromDict(const py::dict& history);

/// The result of a run or of an ask/tell loop so far, as Python sees it (sges.Result).
struct PyResult {
  py::object xbest;                     ///< The best point evaluated (None before any).
  double fbest = 0.0;                   ///< Its value (inf before any).
  std::int64_t evaluations = 0;         ///< Evaluations spent.
  std::int64_t iterations = 0;          ///< Iterations completed.
  py::object mean;                      ///< The iterate (the mean of the search distribution).
  py::list stop;                        ///< Why it stopped ("termination: message"); empty if it did not.
  std::string termination = "not_run";  ///< The Termination's name.
  std::string message;                  ///< A sentence about the end.
  double final_loss = 0.0;              ///< f at the final iterate (NaN if not recorded).
  double seconds = 0.0;                 ///< Wall-clock seconds.
  std::uint64_t seed = 0;               ///< The run's seed.
  py::dict history;                     ///< The history, as HistoryDict gives it.
  py::list restarts;                    ///< The runs of a CMA-ES with restarts, as RestartsOf gives them.
};

/// Returns the runs of a RestartingCmaes as a list of dicts (the columns of restarts.csv); [] for another.
py::list RestartsOf(const Strategy& strategy);

/// Returns a run's result as a PyResult.
PyResult ToPyResult(const RunResult& r, std::uint64_t seed);

/// Parses JSON text, raising ValueError naming what on failure.
nlohmann::json ParseJson(const std::string& text, const std::string& what);

/// Binds the ask/tell strategies and the options introspection (strategies.cc).
void BindStrategies(py::module_& m);
/// Binds the benchmark functions, minimize and initial_point (minimize.cc).
void BindMinimize(py::module_& m);
/// Binds sges._sges.rl: training and evaluating linear policies (rl.cc).
void BindRl(py::module_& m);

}  // namespace sges::python
