// Subcommands of the handplan CLI. Each registers itself on the app and stores
// its exit code (docs/FORMATS.md: 0 success, 1 no path / in collision, 2 bad
// input, 3 a capacity exhausted).
#pragma once

#include <CLI/CLI.hpp>

#include "json_reader.hpp"

namespace handplan::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitNoPath = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitCapacity = 3;

void add_check_command(CLI::App& app);
void add_plan_command(CLI::App& app);
void add_validate_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_view_command(CLI::App& app);

// The exit code of a file that does not load: 3 for an input beyond a
// compiled capacity (io::CapacityError), 2 otherwise.
inline int exit_for_load_error(const io::LoadError& e) {
  return dynamic_cast<const io::CapacityError*>(&e) != nullptr ? kExitCapacity : kExitBadInput;
}
// import-urdf and import-moveit (tools/import/, where built).
void add_import_commands(CLI::App& app);

void set_exit_code(int code);
int exit_code();

}  // namespace handplan::cli
