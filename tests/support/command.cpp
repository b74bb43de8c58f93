#include "command.hpp"

#include <doctest/doctest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

#include "test_support.hpp"

namespace handplan::test {
namespace {
std::string scratch_dir() {
  return binary_dir() + "/test-scratch/" + std::to_string(static_cast<long long>(getpid()));
}
}  // namespace

std::string scratch_path(const std::string& name) {
  const std::string dir = scratch_dir();
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  REQUIRE_MESSAGE(!ec, "cannot make the scratch folder " << dir << ": " << ec.message());
  return dir + "/" + name;
}

void remove_scratch() {
  std::error_code ec;
  std::filesystem::remove_all(scratch_dir(), ec);  // best effort: leftovers only cost disk
}

CommandResult run_command(const std::string& command) {
  static int calls = 0;
  const std::string err_file = scratch_path("stderr-" + std::to_string(++calls) + ".txt");
  CommandResult r;
  FILE* p = popen((command + " 2>" + err_file).c_str(), "r");
  REQUIRE_MESSAGE(p != nullptr, "popen failed for: " << command);
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream e(err_file);
  std::ostringstream text;
  text << e.rdbuf();
  r.err = text.str();
  return r;
}

}  // namespace handplan::test
