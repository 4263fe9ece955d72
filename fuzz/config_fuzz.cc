// libFuzzer target: the JSON config reader (`--config`, `--resume`) rejects any bytes with a CLI11 error.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "../apps/sges/json_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // An app with a command and an option, as main's, so that the reader's note of which options a file gives
  // is exercised too.
  static CLI::App* const app = [] {
    auto* a = new CLI::App;
    a->add_subcommand("run")->add_option("--dim");
    return a;
  }();
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    sges::cli::JsonConfig(app).from_config(in);
  } catch (const CLI::Error&) {
  }
  return 0;
}
