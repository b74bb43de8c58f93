// The handplan command: check, plan, validate, bench, view (docs/FORMATS.md).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "json_reader.hpp"
#include "output_file.hpp"

namespace {

// A first argument that is neither an option nor a subcommand: name it (CLI11
// would only say that a subcommand is required).
bool unknown_subcommand(CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return false;
  std::string names;
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    if (sub->get_name() == argv[1]) return false;
    names += (names.empty() ? "" : ", ") + sub->get_name();
  }
  std::cerr << "handplan: unknown subcommand " << handplan::io::printable(argv[1]) << " (expected one of: " << names
            << "; see handplan --help)\n";
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"handplan: a heap-free PMD-subspace motion planner for anthropomorphic hand-arm systems"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(HANDPLAN_CLI_VERSION));
  handplan::cli::add_check_command(app);
  handplan::cli::add_plan_command(app);
  handplan::cli::add_bench_command(app);
  handplan::cli::add_validate_command(app);
  handplan::cli::add_view_command(app);
#ifdef HANDPLAN_HAVE_IMPORT
  handplan::cli::add_import_commands(app);
#endif
  if (unknown_subcommand(app, argc, argv)) return handplan::cli::kExitBadInput;
  int code = 0;
  try {
    app.parse(argc, argv);
    code = handplan::cli::exit_code();
  } catch (const CLI::ParseError& e) {
    // --help prints and exits 0; bad arguments are bad input (exit 2).
    const int rc = app.exit(e);
    code = rc == 0 ? 0 : handplan::cli::kExitBadInput;
  } catch (const std::exception& e) {
    // Nothing may abort the program: an error no command caught is still bad input.
    std::cerr << "handplan: " << e.what() << "\n";
    code = handplan::cli::kExitBadInput;
  }
  if (!handplan::io::flush_stdout()) {
    std::cerr << "handplan: cannot write the output to stdout (a full device or a closed pipe)\n";
    return handplan::cli::kExitBadInput;
  }
  return code;
}
