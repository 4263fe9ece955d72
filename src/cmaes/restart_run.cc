#include "sges/cmaes/restart_run.h"

#include "core/enum_names.h"
#include "sges/core/format.h"

namespace sges {
namespace {
const internal::EnumNames<RestartRegime> kRegimes{
    "RestartRegime",
    {{RestartRegime::kFirst, "first"}, {RestartRegime::kLarge, "large"}, {RestartRegime::kSmall, "small"}}};

// A CSV field in double quotes, its quotes doubled.
std::string Quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}
}  // namespace

std::string ToString(RestartRegime regime) { return kRegimes.Name(regime); }

const char* RestartRunsCsvHeader() {
  return "restart,regime,population,sigma0,first_iteration,iterations,evaluations,max_evaluations,stop";
}

std::string RestartRunsCsv(const std::vector<RestartRun>& runs) {
  std::string out = std::string(RestartRunsCsvHeader()) + "\n";
  for (const RestartRun& r : runs) {
    out += Str(r.restart) + "," + ToString(r.regime) + "," + Str(r.population) + "," + Str(r.sigma0) + "," +
           Str(r.first_iteration) + "," + Str(r.iterations) + "," + Str(r.evaluations) + "," +
           Str(r.max_evaluations) + "," + Quoted(r.stop) + "\n";
  }
  return out;
}

}  // namespace sges
