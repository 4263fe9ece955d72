// The strategy flags of `sges run` and `sges train`: one flag per key of the algorithms' options
// descriptions, with the descriptions' docs, defaults and checks.
#pragma once

#include <CLI/CLI.hpp>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "sges/strategy_registry.h"
#include "sges/core/options_description.h"

namespace sges::cli {

/// The flags of a list of option fields on one command; each key is registered once.
class OptionFlags {
 public:
  /// Registers a flag for every field whose key is not in skip and not registered yet; defaults gives
  /// the default shown by --help for a key whose default is not its field's (e.g. "0.01/sqrt(n)").
  void Add(CLI::App* app, const std::vector<OptionField>& fields, const std::set<std::string>& skip = {},
           const std::map<std::string, std::string>& defaults = {});
  /// Returns the values given on the command line or by a config file, by key.
  std::map<std::string, OptionValue> Given() const;
  /// Returns the keys registered.
  std::vector<std::string> keys() const;

 private:
  struct Flag {
    OptionField field;
    std::string text;
    bool on = false;
    CLI::Option* option = nullptr;
  };
  std::vector<std::unique_ptr<Flag>> flags_;  // CLI11 holds pointers to text and on
};

/// Returns the fields of every registered algorithm, in registry order, each key once.
std::vector<OptionField> AllAlgorithmFields();

/// Registers --algo on app, bound to algo, listing the registered algorithms.
void AddAlgoFlag(CLI::App* app, std::string* algo);

}  // namespace sges::cli
