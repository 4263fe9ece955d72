#include <cstdio>
#include <iostream>

#include "commands.h"
#include "sges/strategy_registry.h"
#include "sges/problems/functions.h"

namespace sges::cli {

void AddListCommand(CLI::App* app, CommandAction* action) {
  auto* cmd = app->add_subcommand("list", "List algorithms, functions and environments with their defaults");
  auto* what = new std::string("all");
  cmd->add_option("what", *what, "algorithms, functions, envs or all")
      ->check(CLI::IsMember({"all", "algorithms", "functions", "envs"}));
  cmd->callback([action, what] {
    *action = [what] {
      const bool all = *what == "all";
      if (all || *what == "algorithms") {
        std::cout << "algorithms (--algo):\n";
        for (const auto& e : Algorithms()) std::printf("  %-10s %s\n", e.name.c_str(), e.description.c_str());
        std::cout
            << "  defaults (the paper's black-box setting): --pop 50 --k 20 --warmup k --sigma 0.01/sqrt(n)"
               " --lr 0.5/n --alpha0 0.5 --delta 1.005 --alpha-min 0.3 --alpha-max 0.7 --exploration full\n";
      }
      if (all || *what == "functions") {
        std::cout << "functions (--func), Nevergrad 0.3.0 forms, default --dim 1000 --budget 100000:\n";
        for (const auto& name : BenchmarkFunctionNames()) {
          auto f = MakeBenchmarkFunction(name, 1000);
          std::printf("  %-11s optimum %g\n", name.c_str(), f->optimum_value());
        }
      }
      if (all || *what == "envs") PrintEnvironments(std::cout);
      return 0;
    };
  });
}

}  // namespace sges::cli
