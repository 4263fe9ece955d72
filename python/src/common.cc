#include "common.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <random>

#include "sges/core/bounds_options.h"
#include "sges/es/gradient_es.h"

namespace sges::python {

namespace {

// Returns true for a list, a tuple or an array of one or more dimensions (not a numpy scalar).
bool ListLike(py::handle value) {
  return PyList_Check(value.ptr()) || PyTuple_Check(value.ptr()) ||
         (py::hasattr(value, "ndim") && value.attr("ndim").cast<int>() >= 1);
}

// Returns a list or an array of numbers as a list of numbers; throws py::type_error naming keyword for
// anything else, py::value_error unless it is 1-D.
std::vector<double> ListOfNumbers(py::handle value, const std::string& keyword) {
  DoubleArray a = DoubleArray::ensure(value);
  if (!a) {
    PyErr_Clear();
    throw py::type_error("keyword " + keyword + " takes numbers, not " + py::repr(value).cast<std::string>());
  }
  if (a.ndim() != 1) {
    throw py::value_error("keyword " + keyword + " must be a number or 1-D, not of shape " +
                          py::str(py::tuple(a.attr("shape"))).cast<std::string>());
  }
  return std::vector<double>(a.data(), a.data() + a.shape(0));
}

// Returns true if word is one of Python's reserved words ("lambda").
bool Reserved(const std::string& word) {
  return py::module_::import("keyword").attr("iskeyword")(word).cast<bool>();
}

}  // namespace

std::string Keyword(const std::string& key) {
  std::string k = key;
  std::replace(k.begin(), k.end(), '-', '_');
  if (Reserved(k)) k += '_';  // PEP 8's spelling: lambda_
  return k;
}

std::string KeyOf(const std::string& keyword) {
  std::string k = keyword;
  if (k.size() > 1 && k.back() == '_' && Reserved(k.substr(0, k.size() - 1))) k.pop_back();
  std::replace(k.begin(), k.end(), '_', '-');
  return k;
}

OptionValue ToOptionValue(py::handle value, const std::string& keyword) {
  PyObject* p = value.ptr();
  if (PyBool_Check(p)) return p == Py_True;
  if (py::hasattr(value, "dtype")) {  // a numpy scalar or a 0-d array
    const char kind = value.attr("dtype").attr("kind").cast<std::string>()[0];
    if (kind == 'b') return value.attr("item")().cast<bool>();
    if (kind == 'i' || kind == 'u') return ToOptionValue(value.attr("item")(), keyword);
    if (kind == 'f') return value.attr("item")().cast<double>();
  }
  if (PyLong_Check(p)) {
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(p, &overflow);
    if (overflow == 0) return static_cast<std::int64_t>(v);
    if (overflow > 0) {
      const unsigned long long u = PyLong_AsUnsignedLongLong(p);
      if (!PyErr_Occurred()) return static_cast<std::uint64_t>(u);
      PyErr_Clear();
    }
    throw py::value_error("keyword " + keyword + "=" + py::repr(value).cast<std::string>() +
                          " is refused: out of the range of a 64-bit integer");
  }
  if (PyFloat_Check(p)) return PyFloat_AsDouble(p);
  if (PyUnicode_Check(p)) return value.cast<std::string>();
  throw py::type_error("keyword " + keyword + " takes a bool, a number or a string, not " +
                       py::str(py::type::of(value).attr("__name__")).cast<std::string>());
}

py::object FromOptionValue(const OptionValue& value) {
  return std::visit([](const auto& v) -> py::object { return py::cast(v); }, value);
}

const std::vector<Algorithm>& Algorithms() {
  // The library's registry, with the class each algorithm has in Python.
  static const std::map<std::string, std::string> kClassNames = {
      {"es", "VanillaES"}, {"sges", "SGES"},   {"ges", "GuidedES"},
      {"asebo", "ASEBO"},  {"cmaes", "CMAES"}, {"sep-cmaes", "SepCMAES"}};
  static const std::vector<Algorithm> algorithms = [] {
    std::vector<Algorithm> list;
    for (const AlgorithmEntry& e : sges::Algorithms()) {
      const bool cma = e.family == AlgorithmFamily::kCmaes;
      list.push_back({e.name, kClassNames.at(e.name), e.description, e.fields, cma});
    }
    return list;
  }();
  return algorithms;
}

const Algorithm& AlgorithmNamed(const std::string& name) {
  std::string lower = name;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::string names;
  for (const Algorithm& a : Algorithms()) {
    std::string cls = a.class_name;
    for (char& c : cls) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (a.name == lower || cls == lower || Keyword(a.name) == lower) return a;
    names += (names.empty() ? "" : ", ") + a.name;
  }
  throw py::value_error("algo='" + name + "' is not one of " + names);
}

std::map<std::string, OptionValue> ValuesFromKwargs(const Algorithm& algo, const py::dict& kwargs,
                                                    const std::string& who) {
  std::map<std::string, OptionValue> values;
  for (const auto& [k, v] : kwargs) {
    const std::string keyword = py::str(k).cast<std::string>();
    const std::string given = KeyOf(keyword);
    // The field's key, for its key or an earlier one (an alias: cmaes_pop for lambda_).
    std::string key;
    for (const OptionField& f : algo.fields) {
      if (f.key == given || std::find(f.aliases.begin(), f.aliases.end(), given) != f.aliases.end())
        key = f.key;
    }
    // A list of numbers (the bounds) also takes a list or a 1-D array, one entry per coordinate.
    bool numbers = false;
    for (const OptionField& f : algo.fields)
      numbers = numbers || (f.key == key && f.kind == OptionKind::kNumbers);
    if (algo.cma && given == "pop") key = given;
    if (key.empty() || keyword != Keyword(given)) {
      throw py::type_error(who + "() got an unexpected keyword argument '" + keyword + "'");
    }
    if (v.is_none()) continue;  // None: the default
    values[key] = numbers && ListLike(v) ? OptionValue(ListOfNumbers(v, keyword)) : ToOptionValue(v, keyword);
  }
  return values;
}

void WarnIfStartOutside(const std::map<std::string, OptionValue>& values, const Eigen::VectorXd& x0,
                        const std::string& who) {
  BoundsOptions bounds;
  try {
    for (const char* key : {"lower", "upper"}) {
      const auto it = values.find(key);
      if (it != values.end()) BoundsOptions::Description().Set(&bounds, key, it->second);
    }
  } catch (const OptionError&) {
    return;
  }
  if (!bounds.IsValid(static_cast<int>(x0.size()))) return;
  const std::string note = StartOutsideNote(bounds, x0);
  if (!note.empty() && PyErr_WarnEx(PyExc_UserWarning, (who + ": " + note).c_str(), 2) != 0) {
    throw py::error_already_set();
  }
}

std::uint64_t DrawSeed() {
  std::random_device rd;
  return (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
}

std::uint64_t TakeSeed(std::map<std::string, OptionValue>* values, const std::string& who) {
  const auto it = values->find("seed");
  if (it == values->end()) return DrawSeed();
  static const OptionField field = *GradientEsOptions::Description().Find("seed");
  std::uint64_t seed = 0;
  try {
    seed = std::get<std::uint64_t>(field.Checked(it->second));
  } catch (const OptionError& e) {
    RaiseRefusal(e, who);
  }
  values->erase(it);
  return seed;
}

void RaiseRefusal(const OptionError& e, const std::string& who) {
  const std::string keyword = e.key().empty() ? e.field() : Keyword(e.key());
  throw py::value_error(who + ": " + keyword + "=" + e.value() + " is refused: " + e.reason() + " (" +
                        e.type() + "." + e.field() + ")");
}

BuiltStrategy Build(const Settings& settings, Eigen::VectorXd x0, const std::string& who) {
  return Refusing(who, [&] {
    BuiltStrategy b;
    b.table = MakeNoiseTable(settings);
    b.strategy = MakeStrategy(settings, std::move(x0), b.table, &b.options);
    return b;
  });
}

py::array_t<double> ToArray(const Eigen::VectorXd& v) {
  py::array_t<double> a(v.size());
  std::copy(v.data(), v.data() + v.size(), a.mutable_data());
  return a;
}

Eigen::VectorXd ToVector(py::handle array, const std::string& what, int n) {
  DoubleArray a;
  try {
    a = DoubleArray::ensure(array);
  } catch (const py::error_already_set&) {
    throw;
  }
  if (!a) {
    PyErr_Clear();
    throw py::type_error(what + " must be an array of numbers, not " +
                         py::str(py::type::of(array).attr("__name__")).cast<std::string>());
  }
  if (a.ndim() != 1) {
    throw py::value_error(what + " must be 1-D, not of shape " +
                          py::str(py::tuple(a.attr("shape"))).cast<std::string>());
  }
  if (n >= 0 && a.shape(0) != n) {
    throw py::value_error(what + " has " + std::to_string(a.shape(0)) + " entries, expected " +
                          std::to_string(n));
  }
  Eigen::VectorXd v(a.shape(0));
  std::copy(a.data(), a.data() + a.shape(0), v.data());
  return v;
}

py::dict HistoryDict(const std::vector<IterationRecord>& history) {
  const py::ssize_t rows = static_cast<py::ssize_t>(history.size());
  py::array_t<std::int64_t> iteration(rows), evaluations(rows);
  py::array_t<double> loss(rows), alpha(rows), fraction(rows), cosine(rows), variance(rows), seconds(rows);
  for (py::ssize_t i = 0; i < rows; ++i) {
    const IterationRecord& r = history[static_cast<size_t>(i)];
    iteration.mutable_at(i) = r.iteration;
    evaluations.mutable_at(i) = r.evaluations;
    loss.mutable_at(i) = r.loss;
    alpha.mutable_at(i) = r.alpha;
    fraction.mutable_at(i) = r.subspace_fraction;
    cosine.mutable_at(i) = r.cosine;
    variance.mutable_at(i) = r.variance;
    seconds.mutable_at(i) = r.seconds;
  }
  py::dict d;
  d["iteration"] = iteration;
  d["evaluations"] = evaluations;
  d["loss"] = loss;
  d["alpha"] = alpha;
  d["subspace_fraction"] = fraction;
  d["cosine"] = cosine;
  d["variance"] = variance;
  d["seconds"] = seconds;
  return d;
}

std::vector<IterationRecord> HistoryFromDict(const py::dict& history) {
  auto ints = [&](const char* k) {
    return py::array_t<std::int64_t, py::array::forcecast>::ensure(history[k]);
  };
  auto reals = [&](const char* k) { return DoubleArray::ensure(history[k]); };
  const auto iteration = ints("iteration"), evaluations = ints("evaluations");
  const auto loss = reals("loss"), alpha = reals("alpha"), fraction = reals("subspace_fraction"),
             cosine = reals("cosine"), variance = reals("variance"), seconds = reals("seconds");
  std::vector<IterationRecord> rows(static_cast<size_t>(iteration.size()));
  for (py::ssize_t i = 0; i < iteration.size(); ++i) {
    IterationRecord& r = rows[static_cast<size_t>(i)];
    r.iteration = iteration.at(i);
    r.evaluations = evaluations.at(i);
    r.loss = loss.at(i);
    r.alpha = alpha.at(i);
    r.subspace_fraction = fraction.at(i);
    r.cosine = cosine.at(i);
    r.variance = variance.at(i);
    r.seconds = seconds.at(i);
  }
  return rows;
}

PyResult ToPyResult(const RunResult& r, std::uint64_t seed) {
  PyResult p;
  p.xbest = r.best_x.size() > 0 ? py::object(ToArray(r.best_x)) : py::none();
  p.fbest = r.best_value;
  p.evaluations = r.evaluations;
  p.iterations = r.iterations;
  p.mean = ToArray(r.final_x);
  p.termination = ToString(r.termination);
  p.message = r.message;
  if (r.termination != Termination::kNotRun) {
    p.stop.append(r.message.empty() ? p.termination : p.termination + ": " + r.message);
  }
  p.final_loss = r.final_loss;
  p.seconds = r.seconds;
  p.seed = seed;
  p.history = HistoryDict(r.history);
  return p;
}

nlohmann::json ParseJson(const std::string& text, const std::string& what) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw py::value_error(what + ": not JSON (" + e.what() + ")");
  }
}

}  // namespace sges::python
