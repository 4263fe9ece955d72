// Lets CLI11 read options from a JSON file, so that a run's config.json re-runs it with one command.
#pragma once

#include <CLI/CLI.hpp>
#include <istream>
#include <string>
#include <utility>
#include <vector>

namespace sges::cli {

/// A config file that cannot be read as one; its message is a predicate of the file ("is not valid JSON").
class JsonConfigError : public CLI::ConfigError {
 public:
  /// Takes the predicate, such as "has no \"options\" object".
  explicit JsonConfigError(std::string problem) : CLI::ConfigError(std::move(problem)) {}
};

/// A CLI11 config formatter for the config.json files that runs write.
///
/// The file is {"command": "run", "options": {"flag-name": value, ...}, ...}: the options go to that
/// subcommand, and other top-level keys describe the run and are ignored. Values may be strings,
/// numbers, booleans or arrays of them. An unknown option is an error (CLI11's config extras).
class JsonConfig : public CLI::Config {
 public:
  std::string to_config(const CLI::App* app, bool default_also, bool write_description,
                        std::string prefix) const override;
  std::vector<CLI::ConfigItem> from_config(std::istream& input) const override;
  /// Returns the "command" of the last file read ("" if none was read).
  const std::string& last_command() const { return last_command_; }
  /// Returns the path of the last file read, as given to app's config option ("" if none was read).
  std::string file(const CLI::App& app) const;
  /// Returns what is wrong with the file being read when error was thrown, naming the file: "'c.json' is not
  /// valid JSON (...)", "'c.json' has an unknown option 'foo' for sges run".
  std::string Describe(const CLI::App& app, const CLI::ConfigError& error) const;

 private:
  mutable std::string last_command_;
  mutable int files_read_ = 0;
};

}  // namespace sges::cli
