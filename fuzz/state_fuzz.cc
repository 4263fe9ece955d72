// libFuzzer target: a strategy's LoadState, given a saved state with fuzzer-chosen edits, either refuses it
// (std::invalid_argument or a JSON error) or loads a state the strategy can run on: three more iterations
// on Sphere, whose saved state loads again. Anything else (a crash, a sanitizer report, another exception,
// a loaded state that cannot be saved and loaded back) is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "sges/cmaes/cmaes.h"
#include "sges/cmaes/sep_cmaes.h"
#include "sges/core/noise_table.h"
#include "sges/es/factories.h"
#include "sges/strategy.h"

namespace {

constexpr int kN = 6;

std::shared_ptr<const sges::NoiseTable> Table() {
  static const auto table = std::make_shared<const sges::NoiseTable>(7, 4096);
  return table;
}

template <typename Options>
Options EsOptions(sges::StepKind step) {
  Options o;
  o.es.seed = 3;
  o.es.num_directions = 3;
  o.step.kind = step;
  o.step.learning_rate = 0.05;
  return o;
}

// The strategies under test, each at a point where its state has every part (a full archive, ...).
std::unique_ptr<sges::Strategy> Make(int which) {
  const Eigen::VectorXd x0 = Eigen::VectorXd::LinSpaced(kN, -1.0, 2.0);
  switch (which) {
    case 0:
      return sges::MakeVanillaEs(x0, EsOptions<sges::VanillaEsOptions>(sges::StepKind::kAdam), Table());
    case 1: {
      auto o = EsOptions<sges::SgesOptions>(sges::StepKind::kMomentum);
      o.sampler.subspace_dim = 2;
      o.sampler.warmup = 2;
      return sges::MakeSges(x0, o, Table());
    }
    case 2: {
      auto o = EsOptions<sges::GuidedEsOptions>(sges::StepKind::kSgd);
      o.sampler.subspace_dim = 2;
      o.sampler.warmup = 2;
      return sges::MakeGuidedEs(x0, o, Table());
    }
    case 3: {
      auto o = EsOptions<sges::AseboOptions>(sges::StepKind::kSgd);
      o.sampler.subspace_dim = 3;
      o.sampler.warmup = 3;
      o.sampler.min_components = 2;
      return sges::MakeAsebo(x0, o, Table());
    }
    case 4:
    case 5: {
      sges::CmaesOptions o;
      o.seed = 3;
      o.population = 6;
      o.sigma0 = 0.3;
      if (which == 4) return std::make_unique<sges::Cmaes>(x0, o);
      return std::make_unique<sges::SepCmaes>(x0, o);
    }
  }
  return nullptr;
}
constexpr int kStrategies = 6;

double Sphere(const Eigen::VectorXd& x) { return x.squaredNorm(); }

void Iterate(sges::Strategy& s, int iterations) {
  Eigen::VectorXd point(s.dimension());
  std::vector<double> values;
  for (int t = 0; t < iterations; ++t) {
    const sges::CandidateBatch& batch = s.Ask();
    values.resize(static_cast<std::size_t>(batch.size()));
    for (int j = 0; j < batch.size(); ++j) {
      batch.Point(j, point);
      values[static_cast<std::size_t>(j)] = Sphere(point);
    }
    try {
      s.Tell(values);
    } catch (const sges::NonFiniteUpdate&) {  // a documented outcome of extreme states: the state is kept
    }
  }
}

const nlohmann::json& Saved(int which) {
  static std::vector<nlohmann::json> states = [] {
    std::vector<nlohmann::json> all(kStrategies);
    for (int i = 0; i < kStrategies; ++i) {
      auto s = Make(i);
      Iterate(*s, 12);
      s->SaveState(&all[static_cast<std::size_t>(i)]);
    }
    return all;
  }();
  return states[static_cast<std::size_t>(which)];
}

// The leaves of a JSON value (numbers, strings, booleans, nulls, empty containers) and its containers, as
// pointers.
void Paths(const nlohmann::json& j, const std::string& at, std::vector<std::string>* out) {
  out->push_back(at);
  if (j.is_object()) {
    for (const auto& [key, value] : j.items()) Paths(value, at + "/" + key, out);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) Paths(j[i], at + "/" + std::to_string(i), out);
  }
}

struct Reader {
  const std::uint8_t* data;
  std::size_t size;
  bool empty() const { return size == 0; }
  std::uint8_t Byte() {
    if (size == 0) return 0;
    --size;
    return *data++;
  }
  std::uint32_t U32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v = v << 8 | Byte();
    return v;
  }
  double Double() {
    std::uint64_t bits = static_cast<std::uint64_t>(U32()) << 32 | U32();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
};

nlohmann::json Value(Reader& in, const nlohmann::json& old) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  switch (in.Byte() % 16) {
    case 0: return std::numeric_limits<double>::quiet_NaN();
    case 1: return kInf;
    case 2: return -kInf;
    case 3: return 0.0;
    case 4: return -1;
    case 5: return static_cast<std::int64_t>(in.U32()) - (1LL << 31);
    case 6: return std::numeric_limits<std::int64_t>::max();
    case 7: return in.Double();
    case 8: return nullptr;
    case 9: return std::string("x");
    case 10: return !old.is_boolean() || !old.get<bool>();
    case 11: return nlohmann::json::array();
    case 12: return old.is_number() ? nlohmann::json(old.get<double>() * 1e300) : nlohmann::json(1e300);
    case 13: return old.is_number() ? nlohmann::json(old.get<double>() + 1) : nlohmann::json(1);
    case 14: return old.is_number() ? nlohmann::json(-old.get<double>()) : nlohmann::json(-0.0);
    default: return old.is_number() ? nlohmann::json(old.get<double>() * 0.5) : nlohmann::json(0.5);
  }
}

[[noreturn]] void Finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "state_fuzz: %s: %s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool verbose = std::getenv("STATE_FUZZ_VERBOSE") != nullptr;  // prints the edits
  Reader in{data, size};
  const int which = in.Byte() % kStrategies;
  nlohmann::json state = Saved(which);
  for (int edit = 0; edit < 4 && !in.empty(); ++edit) {
    std::vector<std::string> paths;
    Paths(state, "", &paths);
    const std::string& path = paths[in.U32() % paths.size()];
    if (path.empty()) continue;  // the whole state
    const nlohmann::json::json_pointer pointer(path);
    const std::uint8_t op = in.Byte() % 4;
    if (op == 0) {  // remove the field or element
      nlohmann::json& parent = state[pointer.parent_pointer()];
      if (parent.is_object()) parent.erase(pointer.back());
      if (parent.is_array()) parent.erase(parent.begin() + std::stol(pointer.back()));
    } else if (op == 1 && state[pointer].is_array() && !state[pointer].empty()) {  // lengthen an array
      state[pointer].push_back(state[pointer].back());
    } else {
      state[pointer] = Value(in, state[pointer]);
    }
    if (verbose) {
      const bool gone = !state.contains(pointer);
      std::fprintf(stderr, "strategy %d: %s %s %s\n", which, path.c_str(), op == 0 ? "removed" : "->",
                   gone ? "" : state[pointer].dump().substr(0, 200).c_str());
    }
  }
  auto s = Make(which);
  try {
    s->LoadState(state);
  } catch (const std::invalid_argument&) {
    return 0;
  } catch (const nlohmann::json::exception&) {
    return 0;
  }
  try {
    Iterate(*s, 3);
    nlohmann::json again;
    s->SaveState(&again);
    auto t = Make(which);
    t->LoadState(nlohmann::json::from_cbor(nlohmann::json::to_cbor(again)));
  } catch (const std::exception& e) {
    Finding("a loaded state failed later", e.what());
  }
  return 0;
}
