// The benchmark functions (sges.functions), sges.initial_point and the loop behind sges.minimize.
#include <cmath>
#include <limits>
#include <optional>

#include "common.h"
#include "sges/driver.h"
#include "sges/eval/evaluator.h"
#include "sges/problems/functions.h"

namespace sges::python {
namespace {

// The Python exception that ended a run, kept while the C++ loop unwinds.
struct PendingError {
  std::optional<py::error_already_set> error;  // the first one
  bool interrupted = false;                    // it was a KeyboardInterrupt (Ctrl-C)

  // Keeps e (the first only) and returns the text the C++ exception carries.
  std::string Keep(py::error_already_set&& e) {
    std::string what = e.what();
    if (!error) {
      interrupted = e.matches(PyExc_KeyboardInterrupt);
      error.emplace(std::move(e));
    }
    return what;
  }
};

// Returns f(x) as a double; throws py::type_error unless f returned a real number.
double ValueOf(const py::object& value, const char* who) {
  if (PyFloat_Check(value.ptr())) return PyFloat_AS_DOUBLE(value.ptr());
  const double v = PyFloat_AsDouble(value.ptr());
  if (v == -1.0 && PyErr_Occurred()) {
    PyErr_Clear();
    throw py::type_error(std::string(who) + " must return a real number, not " +
                         py::str(py::type::of(value).attr("__name__")).cast<std::string>());
  }
  return v;
}

// A Python callable as an objective: f(x) on one point, or with vectorized f(X) on a (1, n) batch.
class PyObjective final : public Objective {
 public:
  PyObjective(py::object f, int n, bool vectorized, PendingError* pending)
      : f_(std::move(f)), n_(n), vectorized_(vectorized), pending_(pending) {}
  int dimension() const override { return n_; }
  ThreadSafety thread_safety() const override { return ThreadSafety::kConst; }  // run serially
  std::string name() const override { return "python"; }
  double Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const EvalKey&) const override {
    py::gil_scoped_acquire gil;
    try {
      if (vectorized_) {
        py::array_t<double> batch({py::ssize_t{1}, static_cast<py::ssize_t>(n_)});
        std::copy(x.data(), x.data() + n_, batch.mutable_data());
        DoubleArray v = DoubleArray::ensure(f_(batch));
        if (!v || v.size() != 1) {
          PyErr_Clear();
          PyErr_SetString(PyExc_ValueError,
                          "sges.minimize: a vectorized f must return one value per row of X");
          throw py::error_already_set();
        }
        return v.data()[0];
      }
      py::array_t<double> point(n_);
      std::copy(x.data(), x.data() + n_, point.mutable_data());
      return ValueOf(f_(point), "sges.minimize: f");
    } catch (py::error_already_set& e) {
      throw std::runtime_error(pending_->Keep(std::move(e)));
    } catch (const py::builtin_exception& e) {
      e.set_error();
      throw std::runtime_error(pending_->Keep(py::error_already_set()));
    }
  }
  /// Returns the callable.
  const py::object& function() const { return f_; }

 private:
  py::object f_;
  int n_;
  bool vectorized_;
  PendingError* pending_;
};

// Evaluates a whole batch with one call of a vectorized Python f on a new (m, n) array.
class BatchEvaluator final : public Evaluator {
 public:
  BatchEvaluator(py::object f, PendingError* pending) : f_(std::move(f)), pending_(pending) {}
  void Evaluate(const Objective&, const CandidateBatch& batch, std::span<double> values) override {
    CheckValuesSize(batch, values, "BatchEvaluator");
    const int m = batch.size(), n = batch.dimension();
    py::gil_scoped_acquire gil;
    try {
      py::array_t<double> x({static_cast<py::ssize_t>(m), static_cast<py::ssize_t>(n)});
      double* data = x.mutable_data();
      for (int j = 0; j < m; ++j)
        batch.Point(j, Eigen::Map<Eigen::VectorXd>(data + std::ptrdiff_t{j} * n, n));
      py::object out = f_(x);
      DoubleArray v = DoubleArray::ensure(out);
      if (!v || v.size() != m || v.ndim() > 2) {
        PyErr_Clear();
        const std::string shape =
            py::hasattr(out, "shape") ? py::str(py::tuple(out.attr("shape"))).cast<std::string>() : "none";
        PyErr_SetString(PyExc_ValueError, ("sges.minimize: a vectorized f must return " + std::to_string(m) +
                                           " values, one per row of X, not an array of shape " + shape)
                                              .c_str());
        throw py::error_already_set();
      }
      std::copy(v.data(), v.data() + m, values.begin());
    } catch (py::error_already_set& e) {
      throw CandidateError(0, pending_->Keep(std::move(e)));
    }
  }
  int concurrency() const override { return 1; }

 private:
  py::object f_;
  PendingError* pending_;
};

// Raises the pending Python exception (with a note naming the iteration and the result attached), or
// a RuntimeError for a C++ one.
[[noreturn]] void Raise(PendingError& pending, const std::string& what, std::int64_t iteration,
                        const PyResult& partial) {
  py::object result = py::cast(partial);
  const std::string note = "sges.minimize: raised in iteration " + std::to_string(iteration) +
                           " (the result so far, history included, is the exception's .result)";
  if (pending.error) {
    py::object exc = pending.error->value();
    if (py::hasattr(exc, "add_note")) {
      exc.attr("add_note")(note);
    }
    try {
      exc.attr("result") = result;
      exc.attr("iteration") = iteration;
    } catch (py::error_already_set&) {
      // an exception type that takes no attributes: the note says it all
    }
    throw *pending.error;
  }
  PyErr_SetString(PyExc_RuntimeError, (what + " [" + note + "]").c_str());
  py::error_already_set e;
  try {
    e.value().attr("result") = result;
    e.value().attr("iteration") = iteration;
  } catch (py::error_already_set&) {
  }
  throw e;
}

// The result with the interruption said in its stop reasons.
PyResult Interrupted(const RunResult& r, std::uint64_t seed) {
  PyResult p = ToPyResult(r, seed);
  p.termination = ToString(Termination::kUserStopped);
  p.message = "interrupted (KeyboardInterrupt) after iteration " + std::to_string(r.iterations);
  p.stop = py::list();
  p.stop.append(p.termination + ": " + p.message);
  return p;
}

PyResult Minimize(py::object f, py::handle x0, const std::string& algo_name, double budget, py::object seed,
                  bool vectorized, py::object target, py::object max_seconds, py::object callback,
                  int threads, py::object max_iterations, const py::dict& options) {
  const std::string who = "sges.minimize";
  const Algorithm& algo = AlgorithmNamed(algo_name);
  Eigen::VectorXd x = ToVector(x0, who + ": x0");
  if (x.size() < 1) throw py::value_error(who + ": x0 is empty");
  const int n = static_cast<int>(x.size());
  std::map<std::string, OptionValue> values = ValuesFromKwargs(algo, options, who);
  if (!seed.is_none()) values["seed"] = ToOptionValue(seed, "seed");
  const std::uint64_t run_seed = TakeSeed(&values, who);
  if (threads < 1)
    throw py::value_error(who + ": threads=" + std::to_string(threads) + " is refused: must be >= 1");
  if (!(budget >= 0) || budget > 9.2e18)
    throw py::value_error(who + ": budget=" + py::repr(py::float_(budget)).cast<std::string>() +
                          " is refused: must be >= 0");

  RunOptions run;
  run.max_evaluations = static_cast<std::int64_t>(budget);
  if (!target.is_none()) run.target_value = target.cast<double>();
  if (!max_seconds.is_none()) run.max_seconds = max_seconds.cast<double>();
  if (!max_iterations.is_none()) run.max_iterations = max_iterations.cast<std::int64_t>();
  std::string why;
  if (!run.IsValid(&why)) throw py::value_error(who + ": " + why);

  PendingError pending;
  std::shared_ptr<BenchmarkFunction> builtin;
  std::unique_ptr<Objective> own;
  std::unique_ptr<Evaluator> evaluator;
  if (py::isinstance<BenchmarkFunction>(f)) {
    builtin = f.cast<std::shared_ptr<BenchmarkFunction>>();
    if (builtin->dimension() != n) {
      throw py::value_error(who + ": x0 has " + std::to_string(n) + " entries but " + builtin->name() +
                            " has dimension " + std::to_string(builtin->dimension()));
    }
    evaluator = MakeEvaluator(threads);
  } else {
    if (!PyCallable_Check(f.ptr())) throw py::type_error(who + ": f must be callable");
    own = std::make_unique<PyObjective>(f, n, vectorized, &pending);
    if (vectorized) {
      evaluator = std::make_unique<BatchEvaluator>(f, &pending);
    } else {
      evaluator = std::make_unique<SerialEvaluator>();  // Python holds the GIL: threads would only wait
    }
  }
  const Objective& objective = builtin ? static_cast<const Objective&>(*builtin) : *own;
  WarnIfStartOutside(values, x, who);
  BuiltStrategy built = Build(Settings{algo.name, run_seed, n, values}, std::move(x), who);

  run.on_iteration = [&](const IterationRecord& r, const Strategy& s) -> bool {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      pending.Keep(py::error_already_set());
      return false;
    }
    if (callback.is_none()) return true;
    try {
      py::dict row;
      row["iteration"] = r.iteration;
      row["evaluations"] = r.evaluations;
      row["loss"] = r.loss;
      row["alpha"] = r.alpha;
      row["subspace_fraction"] = r.subspace_fraction;
      row["cosine"] = r.cosine;
      row["variance"] = r.variance;
      row["seconds"] = r.seconds;
      row["mean"] = ToArray(s.current());
      py::object go = callback(row);
      return !(go.is(py::bool_(false)));
    } catch (py::error_already_set& e) {
      if (e.matches(PyExc_StopIteration)) return false;
      pending.Keep(std::move(e));
      return false;
    }
  };

  RunResult result;
  try {
    if (builtin) {
      py::gil_scoped_release release;
      result = sges::Minimize(*built.strategy, objective, *evaluator, run);
    } else {
      result = sges::Minimize(*built.strategy, objective, *evaluator, run);
    }
  } catch (const RunError& e) {
    if (pending.interrupted) return Interrupted(e.result(), run_seed);
    // RunError counts the iterations completed before; the history's row of the failed one would be +1.
    Raise(pending, e.what(), e.iteration() + 1, ToPyResult(e.result(), run_seed));
  } catch (const NonFiniteUpdate& e) {
    throw py::value_error(who + ": " + e.what());
  }
  if (pending.interrupted) return Interrupted(result, run_seed);
  if (pending.error) Raise(pending, "", result.iterations, ToPyResult(result, run_seed));  // the callback's
  PyResult p = ToPyResult(result, run_seed);
  p.restarts = RestartsOf(*built.strategy);
  return p;
}

// Evaluates f on x: one point (1-D) gives a float, a batch (m, n) gives m values.
py::object Call(const BenchmarkFunction& f, py::handle xs) {
  DoubleArray x = DoubleArray::ensure(xs);
  if (!x) {
    PyErr_Clear();
    throw py::type_error("sges.functions." + f.name() + ": x must be an array of numbers");
  }
  const int n = f.dimension();
  if (x.ndim() == 1 && x.shape(0) == n) {
    return py::float_(f.Evaluate(Eigen::Map<const Eigen::VectorXd>(x.data(), n), EvalKey{}));
  }
  if (x.ndim() == 2 && x.shape(1) == n) {
    const py::ssize_t m = x.shape(0);
    py::array_t<double> out(m);
    double* v = out.mutable_data();
    const double* data = x.data();
    {
      py::gil_scoped_release release;
      for (py::ssize_t j = 0; j < m; ++j)
        v[j] = f.Evaluate(Eigen::Map<const Eigen::VectorXd>(data + j * n, n), EvalKey{});
    }
    return out;
  }
  throw py::value_error("sges.functions." + f.name() + ": x must have shape (" + std::to_string(n) +
                        ",) or (m, " + std::to_string(n) + "), not " +
                        py::str(py::tuple(x.attr("shape"))).cast<std::string>());
}

template <class F>
void BindFunction(py::module_& fm, const char* name, const char* doc) {
  py::class_<F, BenchmarkFunction, std::shared_ptr<F>>(fm, name, doc)
      .def(py::init([name](int n) {
             if (n < 1)
               throw py::value_error(std::string("sges.functions.") + name + ": n=" + std::to_string(n) +
                                     " must be >= 1");
             return std::make_shared<F>(n);
           }),
           py::arg("n"));
}

}  // namespace

void BindMinimize(py::module_& m) {
  py::module_ fm = m.def_submodule("functions", "The paper's benchmark functions, evaluated in C++.");
  py::class_<BenchmarkFunction, std::shared_ptr<BenchmarkFunction>>(
      fm, "Function", "A benchmark function: f(x) for one point, f(X) for a (m, n) batch (m values).")
      .def("__call__", &Call, py::arg("x"), "Returns f(x) (a float), or the m values of a (m, n) batch.")
      .def(
          "gradient",
          [](const BenchmarkFunction& f, py::handle x) {
            const Eigen::VectorXd v =
                ToVector(x, "sges.functions." + f.name() + ".gradient: x", f.dimension());
            Eigen::VectorXd g(v.size());
            f.Gradient(v, g);
            return ToArray(g);
          },
          py::arg("x"), "Returns the analytic gradient at x.")
      .def_property_readonly("n", &BenchmarkFunction::dimension, "The dimension.")
      .def_property_readonly("name", &BenchmarkFunction::name, "The function's name.")
      .def_property_readonly("optimum_value", &BenchmarkFunction::optimum_value, "The minimum value.")
      .def_property_readonly(
          "optimum_point", [](const BenchmarkFunction& f) { return ToArray(f.optimum_point()); },
          "A minimiser.")
      .def("__repr__",
           [](const BenchmarkFunction& f) {
             std::string cls = f.name();
             cls[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(cls[0])));
             return "sges.functions." + cls + "(" + std::to_string(f.dimension()) + ")";
           })
      .def(py::pickle([](const BenchmarkFunction& f) { return py::make_tuple(f.name(), f.dimension()); },
                      [](const py::tuple& t) {
                        return std::shared_ptr<BenchmarkFunction>(
                            MakeBenchmarkFunction(t[0].cast<std::string>(), t[1].cast<int>()));
                      }));
  BindFunction<Sphere>(fm, "Sphere", "Sphere: sum x_i^2.");
  BindFunction<Rosenbrock>(fm, "Rosenbrock", "Rosenbrock: sum 100 (x_i^2 - x_{i+1})^2 + (x_i - 1)^2.");
  BindFunction<Rastrigin>(fm, "Rastrigin", "Rastrigin: 10 (n - sum cos(2 pi x_i)) + sum x_i^2.");
  BindFunction<Lunacek>(fm, "Lunacek", "Lunacek bi-Rastrigin as Nevergrad writes it.");
  fm.def(
      "make",
      [](const std::string& name, int n) {
        return Refusing("sges.functions.make",
                        [&] { return std::shared_ptr<BenchmarkFunction>(MakeBenchmarkFunction(name, n)); });
      },
      py::arg("name"), py::arg("n"),
      "Returns the benchmark function named name (sphere, rosenbrock, ...) on R^n.");

  m.def(
      "initial_point",
      [](std::uint64_t seed, int n) {
        if (n < 1) throw py::value_error("sges.initial_point: n=" + std::to_string(n) + " must be >= 1");
        return ToArray(InitialPoint(seed, n));
      },
      py::arg("seed"), py::arg("n"), "Returns theta0 ~ N(0, I_n) drawn from the seed: sges run's start.");
  m.def("_minimize", &Minimize, py::arg("f"), py::arg("x0"), py::arg("algo"), py::arg("budget"),
        py::arg("seed"), py::arg("vectorized"), py::arg("target"), py::arg("max_seconds"),
        py::arg("callback"), py::arg("threads"), py::arg("max_iterations"), py::arg("options"),
        "The loop behind sges.minimize.");
}

}  // namespace sges::python
