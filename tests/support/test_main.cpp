#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <cstdio>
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

// How many test cases passed the command line's filters: ctest runs one test
// case per process by name, and a name that matches nothing must fail rather
// than pass without running anything.
unsigned g_cases_selected = 0;
struct SelectionCounter : doctest::IReporter {
  explicit SelectionCounter(const doctest::ContextOptions&) {}
  void report_query(const doctest::QueryData&) override {}
  void test_run_start() override {}
  void test_run_end(const doctest::TestRunStats& stats) override { g_cases_selected = stats.numTestCasesPassingFilters; }
  void test_case_start(const doctest::TestCaseData&) override {}
  void test_case_reenter(const doctest::TestCaseData&) override {}
  void test_case_end(const doctest::CurrentTestCaseStats&) override {}
  void test_case_exception(const doctest::TestCaseException&) override {}
  void subcase_start(const doctest::SubcaseSignature&) override {}
  void subcase_end() override {}
  void log_assert(const doctest::AssertData&) override {}
  void log_message(const doctest::MessageData&) override {}
  void test_case_skipped(const doctest::TestCaseData&) override {}
};
REGISTER_LISTENER("selection_counter", 1, SelectionCounter);

bool names_test_case(const char* arg) {
  for (const char* prefix : {"--test-case=", "-tc=", "--dt-test-case=", "--dt-tc="}) {
    if (std::strncmp(arg, prefix, std::strlen(prefix)) == 0) return true;
  }
  return false;
}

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
  bool filtered = false;
  for (int i = 1; i < argc; ++i) {
    long long v = 0;
    filtered = filtered || names_test_case(argv[i]);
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
  int result = context.run();
  if (filtered && g_cases_selected == 0 && !context.shouldExit()) {
    std::fprintf(stderr, "test_main: the --test-case filter matches no test case\n");
    result = 1;
  }
  if (result == 0) handplan::test::remove_scratch();
  return result;
}
