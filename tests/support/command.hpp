// Running the project's programs from a test, and per-process scratch files.
//
// ctest runs each test case as its own process, two at a time, so a fixed
// file name in the build folder is shared by concurrent tests: one test's
// stderr once ended up in another's check. scratch_path() names files inside
// a folder of this process's own.
#pragma once

#include <string>

namespace handplan::test {

// <build>/test-scratch/<pid>/<name>; the folder is made on first use and
// removed when the suite exits with every test passed (kept for a look
// otherwise).
std::string scratch_path(const std::string& name);

struct CommandResult {
  int exit_code = -1;  // -1 when the command did not exit normally
  std::string out;     // stdout
  std::string err;     // stderr
};

// Runs `command` through the shell and captures stdout and stderr.
CommandResult run_command(const std::string& command);

// Removes this process's scratch folder (test_main calls it after a clean run).
void remove_scratch();

}  // namespace handplan::test
