// A per-process scratch directory for tests that write files, removed when the test process exits.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <map>
#include <string>
#include <system_error>

namespace sges_test {

/// Returns temp_directory_path()/<prefix>_<pid>, created; it and all in it are removed at process exit.
inline std::filesystem::path ScratchDir(const std::string& prefix) {
  // Destroyed after main returns (gtest_main's RUN_ALL_TESTS has finished): removes every directory made.
  struct Registry {
    std::map<std::string, std::filesystem::path> dirs;
    ~Registry() {
      for (const auto& [prefix, dir] : dirs) {
        std::error_code ignored;
        std::filesystem::remove_all(dir, ignored);
      }
    }
  };
  static Registry registry;
  auto [it, added] = registry.dirs.try_emplace(
      prefix, std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(::getpid())));
  std::filesystem::create_directories(it->second);
  return it->second;
}

/// Returns ScratchDir(prefix)/name after removing whatever a previous test left there (it is not created).
inline std::filesystem::path EmptyScratchDir(const std::string& prefix, const std::string& name) {
  const std::filesystem::path dir = ScratchDir(prefix) / name;
  std::filesystem::remove_all(dir);
  return dir;
}

}  // namespace sges_test
