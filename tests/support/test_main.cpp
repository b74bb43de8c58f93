#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "command.hpp"
#include "test_support.hpp"

namespace {
int g_sweep_count = -1;
long long g_sweep_seed = -1;

bool take_option(const char* arg, const char* name, long long& out) {
  const std::size_t n = std::strlen(name);
  if (std::strncmp(arg, name, n) != 0 || arg[n] != '=') return false;
  out = std::atoll(arg + n + 1);
  return true;
}
}  // namespace

namespace handplan::test {

int sweep_count(int fallback) {
  if (g_sweep_count > 0) return g_sweep_count;
  if (const char* env = std::getenv("HANDPLAN_SWEEP_COUNT")) {
    const int n = std::atoi(env);
    if (n > 0) return n;
  }
  return fallback;
}

std::uint64_t sweep_seed(std::uint64_t fallback) {
  if (g_sweep_seed >= 0) return static_cast<std::uint64_t>(g_sweep_seed);
  if (const char* env = std::getenv("HANDPLAN_SWEEP_SEED")) return std::strtoull(env, nullptr, 10);
  return fallback;
}

std::string source_dir() { return HANDPLAN_SOURCE_DIR; }
std::string binary_dir() { return HANDPLAN_BINARY_DIR; }
std::string shared_dir() {
  struct stat st {};
  const std::string dir = HANDPLAN_SHARED_DIR;
  if (stat((dir + "/data/kautham-sah").c_str(), &st) == 0) return dir;
  return std::string();
}

}  // namespace handplan::test

int main(int argc, char** argv) {
  std::vector<char*> rest;
  rest.push_back(argv[0]);
  for (int i = 1; i < argc; ++i) {
    long long v = 0;
    if (take_option(argv[i], "--sweep-count", v)) {
      g_sweep_count = static_cast<int>(v);
    } else if (take_option(argv[i], "--sweep-seed", v)) {
      g_sweep_seed = v;
    } else {
      rest.push_back(argv[i]);
    }
  }
  doctest::Context context;
  context.applyCommandLine(static_cast<int>(rest.size()), rest.data());
  const int result = context.run();
  if (result == 0) handplan::test::remove_scratch();
  return result;
}
