// The handplan command: check, plan, bench, validate, view.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"handplan: a heap-free PMD-subspace motion planner for anthropomorphic hand-arm systems"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(HANDPLAN_CLI_VERSION));
  handplan::cli::add_check_command(app);
  handplan::cli::add_plan_command(app);
  handplan::cli::add_bench_command(app);
  handplan::cli::add_validate_command(app);
  handplan::cli::add_view_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help prints and exits 0; bad arguments are bad input (exit 2).
    const int rc = app.exit(e);
    return rc == 0 ? 0 : handplan::cli::kExitBadInput;
  }
  return handplan::cli::exit_code();
}
