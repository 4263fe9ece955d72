// The ask/tell strategies: sges._sges.Strategy, which the Python classes SGES, VanillaES, ... derive from.
#include <chrono>
#include <cmath>
#include <limits>

#include "common.h"
#include "sges/cmaes/cmaes_options.h"
#include "sges/cmaes/restarting_cmaes.h"
#include "sges/es/factories.h"

namespace sges::python {

py::list RestartsOf(const Strategy& strategy) {
  py::list out;
  const auto* restarting = dynamic_cast<const RestartingCmaes*>(&strategy);
  if (restarting == nullptr) return out;
  for (const RestartRun& r : restarting->runs()) {
    py::dict d;
    d["restart"] = r.restart;
    d["regime"] = ToString(r.regime);
    d["population"] = r.population;
    d["sigma0"] = r.sigma0;
    d["first_iteration"] = r.first_iteration;
    d["iterations"] = r.iterations;
    d["evaluations"] = r.evaluations;
    d["max_evaluations"] = r.max_evaluations;
    d["stop"] = r.stop;
    out.append(d);
  }
  return out;
}

/// A strategy driven by ask/tell from Python, with the history and the best point of what it was told.
class PyStrategy {
 public:
  /// Builds algorithm algo at x0 with the options in kwargs (keywords of the options description).
  PyStrategy(const std::string& algo, py::handle x0, const py::dict& kwargs) : algo_(AlgorithmNamed(algo)) {
    who_ = "sges." + algo_.class_name;
    Eigen::VectorXd x = ToVector(x0, who_ + ": x0");
    if (x.size() < 1) throw py::value_error(who_ + ": x0 is empty");
    values_ = ValuesFromKwargs(algo_, kwargs, who_);
    seed_ = TakeSeed(&values_, who_);
    n_ = static_cast<int>(x.size());
    WarnIfStartOutside(values_, x, who_);
    Create(std::move(x));
    Row0();
  }

  /// Rebuilds a strategy from what State() returned (pickle).
  explicit PyStrategy(const py::dict& state) : algo_(AlgorithmNamed(state["algo"].cast<std::string>())) {
    who_ = "sges." + algo_.class_name;
    seed_ = state["seed"].cast<std::uint64_t>();
    n_ = state["n"].cast<int>();
    const nlohmann::json options = ParseJson(state["options"].cast<std::string>(), who_ + " state options");
    for (auto it = options.begin(); it != options.end(); ++it) {
      if (it.key() == "algo" || it.key() == "seed") continue;
      const OptionField* field = nullptr;
      for (const OptionField& f : algo_.fields) {
        if (f.key == it.key()) field = &f;
      }
      if (field == nullptr)
        throw py::value_error(who_ + ": the state has an unknown option '" + it.key() + "'");
      values_[it.key()] = Refusing(who_, [&] { return FromJsonValue(it.value(), *field); });
    }
    Create(Eigen::VectorXd::Zero(n_));
    const nlohmann::json saved = ParseJson(state["state"].cast<std::string>(), who_ + " state");
    Refusing(who_, [&] { built_.strategy->LoadState(saved); });
    history_ = HistoryFromDict(state["history"].cast<py::dict>());
    fmin_ = state["fmin"].cast<std::vector<double>>();
    evaluations_ = state["evaluations"].cast<std::int64_t>();
    fbest_ = state["fbest"].cast<double>();
    if (!state["xbest"].is_none()) xbest_ = ToVector(state["xbest"], who_ + " state xbest", n_);
    seconds_offset_ = state["seconds"].cast<double>();
  }

  /// Returns everything needed to continue bit-identically: options, the strategy's state and the history.
  py::dict State() const {
    nlohmann::json saved;
    built_.strategy->SaveState(&saved);
    py::dict d;
    d["format"] = "sges-python-strategy-1";
    d["algo"] = algo_.name;
    d["seed"] = seed_;
    d["n"] = n_;
    d["options"] = built_.options.dump();
    d["state"] = saved.dump();
    d["history"] = HistoryDict(history_);
    d["fmin"] = fmin_;
    d["evaluations"] = evaluations_;
    d["fbest"] = fbest_;
    d["xbest"] = xbest_.size() > 0 ? py::object(ToArray(xbest_)) : py::none();
    d["seconds"] = Seconds();
    return d;
  }

  /// Returns the candidates of this iteration as a new (m, n) array; asking again before tell returns the
  /// same candidates.
  py::array_t<double> Ask() {
    if (batch_ == nullptr)
      batch_ = &Refusing(who_, [&]() -> const CandidateBatch& { return built_.strategy->Ask(); });
    const int m = batch_->size();
    py::array_t<double> x({static_cast<py::ssize_t>(m), static_cast<py::ssize_t>(n_)});
    double* data = x.mutable_data();
    for (int j = 0; j < m; ++j) {
      batch_->Point(j, Eigen::Map<Eigen::VectorXd>(data + static_cast<std::ptrdiff_t>(j) * n_, n_));
    }
    asked_ = x;
    return x;
  }

  /// Tells the values of the last ask: tell(F), or tell(X, F) with X checked against the candidates asked.
  void Tell(py::handle first, py::handle second) {
    py::handle values = second.is_none() ? first : second;
    if (batch_ == nullptr) throw py::value_error(who_ + ".tell: no candidates asked (call ask() first)");
    const int m = batch_->size();
    if (!second.is_none()) CheckCandidates(first, m);
    DoubleArray f = DoubleArray::ensure(values);
    if (!f) {
      PyErr_Clear();
      throw py::type_error(who_ + ".tell: the values must be an array of numbers, not " +
                           py::str(py::type::of(values).attr("__name__")).cast<std::string>());
    }
    if (f.ndim() != 1 || f.shape(0) != m) {
      throw py::value_error(who_ + ".tell: the values must have shape (" + std::to_string(m) +
                            ",), one per candidate, not " +
                            py::str(py::tuple(f.attr("shape"))).cast<std::string>());
    }
    const std::span<const double> v(f.data(), static_cast<size_t>(m));
    // The best candidate, formed before Tell moves the batch's center.
    int best = -1;
    double least = std::numeric_limits<double>::infinity();
    for (int j = 0; j < m; ++j) {
      if (std::isfinite(v[j]) && v[j] < least) least = v[j], best = j;
    }
    Eigen::VectorXd best_x;
    if (best >= 0 && least < fbest_) {
      best_x.resize(n_);
      batch_->Point(best, best_x);
    }
    Refusing(who_ + ".tell", [&] { built_.strategy->Tell(v); });
    batch_ = nullptr;
    asked_ = py::none();
    evaluations_ += m;
    if (best_x.size() > 0) {
      fbest_ = least;
      xbest_ = std::move(best_x);
    }
    const StrategyInfo info = built_.strategy->info();
    IterationRecord r;
    r.iteration = built_.strategy->iteration();
    r.evaluations = evaluations_;
    r.alpha = info.alpha;
    r.subspace_fraction = info.subspace_fraction;
    r.seconds = Seconds();
    history_.push_back(r);
    fmin_.push_back(least);
  }

  /// Returns why the strategy cannot usefully go on, as a list (empty while it can).
  py::list Stop() const {
    py::list reasons;
    const std::string why = built_.strategy->StopReason();
    if (!why.empty()) reasons.append(why);
    return reasons;
  }

  /// Returns the mean as a read-only view into the strategy (valid until the next tell).
  py::array Mean(py::object self) const {
    const Eigen::VectorXd& x = built_.strategy->current();
    py::array a(py::dtype::of<double>(), {static_cast<py::ssize_t>(x.size())}, {sizeof(double)}, x.data(),
                self);
    a.attr("setflags")(py::arg("write") = false);
    return a;
  }

  /// Returns the result so far.
  PyResult Result() const {
    PyResult p;
    p.xbest = xbest_.size() > 0 ? py::object(ToArray(xbest_)) : py::none();
    p.fbest = fbest_;
    p.evaluations = evaluations_;
    p.iterations = built_.strategy->iteration();
    p.mean = ToArray(built_.strategy->current());
    p.stop = Stop();
    p.termination = p.stop.empty() ? "not_run" : "strategy_stopped";
    p.message = built_.strategy->StopReason();
    p.final_loss = std::numeric_limits<double>::quiet_NaN();
    p.seconds = Seconds();
    p.seed = seed_;
    p.history = History();
    p.restarts = RestartsOf(*built_.strategy);
    return p;
  }

  /// Returns the history: the columns of history.csv (loss, cosine and variance NaN: unknown here) and fmin,
  /// the least value told in each iteration.
  py::dict History() const {
    py::dict d = HistoryDict(history_);
    d["fmin"] = py::array_t<double>(static_cast<py::ssize_t>(fmin_.size()), fmin_.data());
    return d;
  }

  /// Returns the options as `sges run` records them (key: value).
  py::dict Options() const {
    py::dict d;
    for (auto it = built_.options.begin(); it != built_.options.end(); ++it) {
      d[py::str(Keyword(it.key()))] = py::module_::import("json").attr("loads")(it.value().dump());
    }
    return d;
  }

  const Algorithm& algo() const { return algo_; }
  std::uint64_t seed() const { return seed_; }
  int n() const { return n_; }
  const Strategy& strategy() const { return *built_.strategy; }
  /// Returns the last ask's batch size, or the next one's (asking for it).
  py::object Sigma() const {
    const double s = built_.strategy->info().sigma;
    return std::isnan(s) ? py::object(py::none()) : py::object(py::float_(s));
  }

 private:
  void Create(Eigen::VectorXd x0) {
    Settings s{algo_.name, seed_, n_, values_};
    built_ = Build(s, std::move(x0), who_);
    start_ = std::chrono::steady_clock::now();
  }

  void Row0() {
    IterationRecord r;
    const StrategyInfo info = built_.strategy->info();
    r.alpha = info.alpha;
    r.subspace_fraction = info.subspace_fraction;
    history_.assign(1, r);
    fmin_.assign(1, std::numeric_limits<double>::quiet_NaN());
  }

  double Seconds() const {
    return seconds_offset_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

  // Checks that X holds the candidates of the last ask: the array ask returned, or an equal one.
  void CheckCandidates(py::handle xs, int m) const {
    if (xs.is(asked_)) return;
    DoubleArray x = DoubleArray::ensure(xs);
    if (!x) {
      PyErr_Clear();
      throw py::type_error(who_ + ".tell: X must be an array of numbers");
    }
    if (x.ndim() != 2 || x.shape(0) != m || x.shape(1) != n_) {
      throw py::value_error(who_ + ".tell: X must have shape (" + std::to_string(m) + ", " +
                            std::to_string(n_) + "), the candidates asked, not " +
                            py::str(py::tuple(x.attr("shape"))).cast<std::string>());
    }
    Eigen::VectorXd point(n_);
    for (int j = 0; j < m; ++j) {
      batch_->Point(j, point);
      for (int i = 0; i < n_; ++i) {
        if (x.at(j, i) != point[i]) {
          throw py::value_error(who_ + ".tell: X is not what ask() returned (row " + std::to_string(j) +
                                ", column " + std::to_string(i) +
                                " differs): tell the values of the candidates asked");
        }
      }
    }
  }

  const Algorithm& algo_;
  std::string who_;
  std::uint64_t seed_ = 0;
  int n_ = 0;
  std::map<std::string, OptionValue> values_;
  BuiltStrategy built_;
  const CandidateBatch* batch_ = nullptr;
  py::object asked_ = py::none();
  std::vector<IterationRecord> history_;
  std::vector<double> fmin_;
  std::int64_t evaluations_ = 0;
  Eigen::VectorXd xbest_;
  double fbest_ = std::numeric_limits<double>::infinity();
  std::chrono::steady_clock::time_point start_;
  double seconds_offset_ = 0.0;
};

namespace {

// Returns the fields of an algorithm as a list of dicts (keyword, key, doc, kind, default, ...).
py::list FieldsOf(const Algorithm& a) {
  py::list out;
  auto add = [&](const OptionField& f) {
    static const char* kinds[] = {"bool", "int", "unsigned", "float", "choice", "numbers"};
    py::dict d;
    d["keyword"] = Keyword(f.key);
    d["key"] = f.key;
    d["name"] = f.name;
    py::list aliases;
    for (const std::string& a : f.aliases) aliases.append(Keyword(a));
    d["aliases"] = aliases;
    d["doc"] = f.doc;
    d["kind"] = kinds[static_cast<int>(f.kind)];
    d["default"] = FromOptionValue(f.default_value);
    d["accepted"] = f.Accepted();
    if (f.kind == OptionKind::kChoice) d["choices"] = f.choices;
    out.append(d);
  };
  for (const OptionField& f : a.fields) add(f);
  if (a.cma) {
    OptionField pop = *GradientEsOptions::Description().Find("pop");
    pop.doc = "P: lambda = 2 pop candidates per iteration unless lambda_ gives it";
    add(pop);
  }
  return out;
}

}  // namespace

void BindStrategies(py::module_& m) {
  py::class_<PyResult>(m, "Result", "What a run produced (or an ask/tell loop so far).")
      .def_readonly("xbest", &PyResult::xbest, "The best point evaluated (None before any).")
      .def_readonly("fbest", &PyResult::fbest, "Its value.")
      .def_readonly("evaluations", &PyResult::evaluations, "Evaluations spent.")
      .def_readonly("iterations", &PyResult::iterations, "Iterations completed.")
      .def_readonly("mean", &PyResult::mean, "The final iterate (the mean of the search distribution).")
      .def_readonly("stop", &PyResult::stop,
                    "Why it stopped: a list of 'termination: message' (empty if not).")
      .def_readonly("termination", &PyResult::termination, "The termination's name (budget_exhausted, ...).")
      .def_readonly("message", &PyResult::message, "A sentence about the end.")
      .def_readonly("final_loss", &PyResult::final_loss, "f at the final iterate (NaN if not recorded).")
      .def_readonly("seconds", &PyResult::seconds, "Wall-clock seconds.")
      .def_readonly("seed", &PyResult::seed, "The run's seed.")
      .def_readonly("history", &PyResult::history,
                    "The history: a dict of arrays, the columns of history.csv.")
      .def_readonly("restarts", &PyResult::restarts,
                    "CMA-ES with restarts: one dict per run (restart, regime, population, sigma0, "
                    "first_iteration, iterations, evaluations, max_evaluations, stop); [] without.")
      .def("__repr__", [](const PyResult& r) {
        return "sges.Result(fbest=" + py::repr(py::float_(r.fbest)).cast<std::string>() +
               ", final_loss=" + py::repr(py::float_(r.final_loss)).cast<std::string>() +
               ", evaluations=" + std::to_string(r.evaluations) +
               ", iterations=" + std::to_string(r.iterations) + ", termination='" + r.termination + "')";
      });

  py::class_<PyStrategy>(m, "Strategy", "An ask/tell strategy; use the classes SGES, VanillaES, ... of sges.")
      .def(py::init<const std::string&, py::handle, const py::dict&>(), py::arg("algo"), py::arg("x0"),
           py::arg("options"), "Builds algorithm algo at x0 with options (a dict of keyword arguments).")
      .def("ask", &PyStrategy::Ask, "Returns the candidates of this iteration as a new (m, n) float64 array.")
      .def("tell", &PyStrategy::Tell, py::arg("X"), py::arg("F") = py::none(),
           "Tells the values of the last ask: tell(F) or tell(X, F) (X checked against what was asked).")
      .def("stop", &PyStrategy::Stop, "Returns why the strategy cannot usefully go on (empty while it can).")
      .def_property_readonly(
          "mean", [](py::object self) { return self.cast<PyStrategy&>().Mean(self); },
          "The current iterate, a read-only view (valid until the next tell).")
      .def_property_readonly("result", &PyStrategy::Result, "The result so far (xbest, fbest, ...).")
      .def_property_readonly(
          "history", &PyStrategy::History,
          "The history: history.csv's columns (loss, cosine, variance unknown: NaN) and fmin.")
      .def_property_readonly("options", &PyStrategy::Options,
                             "Every option, by keyword, as sges run records it.")
      .def_property_readonly(
          "algo", [](const PyStrategy& s) { return s.algo().name; }, "The algorithm's name.")
      .def_property_readonly("seed", &PyStrategy::seed, "The run seed.")
      .def_property_readonly("n", &PyStrategy::n, "The dimension.")
      .def_property_readonly(
          "iteration", [](const PyStrategy& s) { return s.strategy().iteration(); }, "Completed iterations.")
      .def_property_readonly("sigma", &PyStrategy::Sigma, "The perturbation or step size (None if unknown).")
      .def_property_readonly(
          "restarts", [](const PyStrategy& s) { return RestartsOf(s.strategy()); },
          "CMA-ES with restarts: one dict per run so far (the columns of restarts.csv); [] without.")
      .def("_state", &PyStrategy::State, "Returns the state that pickling saves.")
      .def(py::pickle([](const PyStrategy& s) { return s.State(); },
                      [](const py::dict& state) { return PyStrategy(state); }));

  py::list algorithms;
  for (const Algorithm& a : Algorithms()) {
    py::dict d;
    d["name"] = a.name;
    d["class_name"] = a.class_name;
    d["description"] = a.description;
    d["fields"] = FieldsOf(a);
    algorithms.append(d);
  }
  m.attr("_algorithms") = algorithms;
}

}  // namespace sges::python
