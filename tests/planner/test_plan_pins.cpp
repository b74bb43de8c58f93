// Plan pins: every committed scene (config/scenarios/**) planned by every
// planner for seeds 1..10, compared with tests/planner/plan_pins.txt — the
// status, the dimension, the number of waypoints and a hash of the waypoints'
// bits. A change that alters any plan fails here, naming the scene, planner
// and seed; a change that alters plans on purpose regenerates the pins
// (tools/dev/pin_plans.sh, CONTRIBUTING.md) and says why in its commit.
//
// The pins hold for the portable x86-64 build only: another ISA may round the
// last bits of a plan differently (docs/CROSS.md), and so does an AVX2 build
// (HANDPLAN_HOST_ISA=avx2): the batched checker's verdicts do not depend on
// the lane width (test_batch_check.cpp), but the rest of the planners'
// arithmetic is compiled for AVX too (Eigen's packets are 4 doubles wide
// there), and their plans differ in the waypoints' last bits. The test skips
// in both cases. The portable build's plans do not depend on the CPU. The sweep count N reduces the seeds
// to 1..N/10 (at least 1, at most 10; the default N = 100 takes all 10), so
// the sanitizer runs (N = 10) plan one seed per scene and planner.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "run_planner.hpp"
#include "scenario_io.hpp"
#include "test_support.hpp"

using namespace handplan;

namespace {
namespace pins {
#if defined(__x86_64__) && !defined(__AVX__)

constexpr int kSeeds = 10;
const char* const kPlanners[] = {"pmd", "pmd-connect", "prm", "rrtc"};

std::string pin_file() { return test::source_dir() + "/tests/planner/plan_pins.txt"; }

// The committed scenes, relative to the source tree, sorted.
std::vector<std::string> scenes() {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  const fs::path root = test::source_dir();
  for (const auto& e : fs::recursive_directory_iterator(root / "config" / "scenarios")) {
    if (e.is_regular_file() && e.path().extension() == ".json") {
      out.push_back(e.path().lexically_relative(root).generic_string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// FNV-1a 64 over the bit patterns of every waypoint's doubles, in order.
std::uint64_t path_hash(const PlanResult& r) {
  std::uint64_t h = 14695981039346656037ull;
  for (const DofVector& x : r.path) {
    for (int i = 0; i < x.size(); ++i) {
      const double v = x[i];
      std::uint64_t bits = 0;
      std::memcpy(&bits, &v, sizeof bits);
      for (int b = 0; b < 8; ++b) {
        h ^= (bits >> (8 * b)) & 0xffu;
        h *= 1099511628211ull;
      }
    }
  }
  return h;
}

struct Pin {
  std::string status;
  int dimension = 0;
  std::size_t waypoints = 0;
  std::uint64_t hash = 0;
  bool operator==(const Pin& o) const {
    return status == o.status && dimension == o.dimension && waypoints == o.waypoints && hash == o.hash;
  }
};
using Key = std::tuple<std::string, std::string, int>;  // scene, planner, seed

std::string describe(const Pin& p) {
  std::ostringstream o;
  o << p.status << " j " << p.dimension << ", " << p.waypoints << " waypoints, hash " << std::hex << p.hash;
  return o.str();
}

Pin plan_pin(const io::ScenarioFile& s, const std::string& planner, int seed) {
  PlannerParams params = s.params;
  params.seed = static_cast<std::uint64_t>(seed);
  const io::PlanRun& run = io::run_planner(s, planner, params);
  Pin p;
  p.status = status_name(run.result.status);
  p.dimension = run.result.dimension;
  p.waypoints = run.result.path.size();
  p.hash = path_hash(run.result);
  return p;
}

std::map<Key, Pin> read_pins(const std::string& path) {
  std::map<Key, Pin> out;
  std::ifstream in(path);
  REQUIRE_MESSAGE(in.good(), path << ": cannot be read (tools/dev/pin_plans.sh writes it)");
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    std::string scene, planner, hash_text;
    int seed = 0;
    Pin p;
    row >> scene >> planner >> seed >> p.status >> p.dimension >> p.waypoints >> hash_text;
    REQUIRE_MESSAGE(!row.fail(), path << ":" << line_no << ": expected 'scene planner seed status j waypoints hash'");
    p.hash = std::strtoull(hash_text.c_str(), nullptr, 16);
    out[Key{scene, planner, seed}] = p;
  }
  return out;
}

// The pins of one planner: every committed scene, seeds 1..sweep count / 10.
void check_pins(const std::string& planner) {
  const std::vector<std::string> scene_files = scenes();
  REQUIRE(scene_files.size() >= 10);
  const std::map<Key, Pin> pinned = read_pins(pin_file());
  // Every committed scene is pinned, and every pinned scene is committed.
  std::set<std::string> pinned_scenes;
  for (const auto& [key, pin] : pinned) {
    if (std::get<1>(key) == planner) pinned_scenes.insert(std::get<0>(key));
  }
  for (const std::string& file : scene_files) {
    CHECK_MESSAGE(pinned_scenes.count(file) == 1, file << " has no " << planner << " pins: run tools/dev/pin_plans.sh");
  }
  for (const std::string& file : pinned_scenes) {
    CHECK_MESSAGE(std::find(scene_files.begin(), scene_files.end(), file) != scene_files.end(),
                  file << " is pinned but not committed: run tools/dev/pin_plans.sh");
  }
  const int seeds = std::max(1, std::min(kSeeds, test::sweep_count(10 * kSeeds) / 10));
  int compared = 0, mismatches = 0;
  for (const std::string& file : scene_files) {
    const io::ScenarioFile s = io::load_scenario(test::source_dir() + "/" + file);
    for (int seed = 1; seed <= seeds; ++seed) {
      const auto it = pinned.find(Key{file, planner, seed});
      if (it == pinned.end()) {
        ++mismatches;
        FAIL_CHECK(file << " " << planner << " seed " << seed << ": no pin");
        continue;
      }
      const Pin now = plan_pin(s, planner, seed);
      ++compared;
      if (now == it->second) continue;
      ++mismatches;
      FAIL_CHECK(file << " " << planner << " seed " << seed << ": plans " << describe(now) << ", pinned "
                      << describe(it->second));
    }
  }
  MESSAGE(planner << ": " << compared << " plans compared with their pins (seeds 1.." << seeds << "), " << mismatches
                  << " differ");
  CHECK(compared >= static_cast<int>(scene_files.size()));
}

#else

void check_pins(const std::string& planner) {
  MESSAGE("plan pins are the portable x86-64 build's (another ISA or an AVX2 build may round the last bits "
          "differently): skipped for "
          << planner);
}

#endif

}  // namespace pins
}  // namespace

TEST_CASE("plan pins: FIND PATH (pmd) plans every committed scene as pinned") { pins::check_pins("pmd"); }
TEST_CASE("plan pins: PMD-Connect plans every committed scene as pinned") { pins::check_pins("pmd-connect"); }
TEST_CASE("plan pins: the full-space PRM plans every committed scene as pinned") { pins::check_pins("prm"); }
TEST_CASE("plan pins: the full-space RRT-Connect plans every committed scene as pinned") { pins::check_pins("rrtc"); }

// Writes the pins of this build to $HANDPLAN_WRITE_PLAN_PINS, every planner and
// seed whatever the sweep count; skipped unless asked for by name with
// --no-skip (tools/dev/pin_plans.sh).
TEST_CASE("plan pins: write the pins" * doctest::skip()) {
#if !defined(__x86_64__) || defined(__AVX__)
  FAIL("plan pins are the portable x86-64 build's: write them with a default (SSE2) x86-64 build");
#else
  const char* out_path = std::getenv("HANDPLAN_WRITE_PLAN_PINS");
  REQUIRE_MESSAGE(out_path != nullptr, "set HANDPLAN_WRITE_PLAN_PINS to the file to write");
  std::ofstream out(out_path);
  REQUIRE_MESSAGE(out.good(), out_path << ": cannot be written");
  out << "# Plan pins: tests/planner/test_plan_pins.cpp checks them, tools/dev/pin_plans.sh writes them (x86-64).\n"
      << "# scene planner seed status j waypoints fnv1a64(waypoints' double bits); the scene's own parameters.\n";
  int rows = 0;
  for (const std::string& file : pins::scenes()) {
    const io::ScenarioFile s = io::load_scenario(test::source_dir() + "/" + file);
    for (const char* planner : pins::kPlanners) {
      for (int seed = 1; seed <= pins::kSeeds; ++seed) {
        const pins::Pin p = pins::plan_pin(s, planner, seed);
        out << file << ' ' << planner << ' ' << seed << ' ' << p.status << ' ' << p.dimension << ' ' << p.waypoints
            << ' ' << std::hex << p.hash << std::dec << '\n';
        ++rows;
      }
    }
  }
  REQUIRE(out.good());
  MESSAGE(rows << " plan pins written to " << std::string(out_path));
#endif
}
