// Scenario files (handplan-scenario/1): the loader, then the checks handplan
// check makes before any planning (ranges, the PMD map, planning coordinates).
#include "fuzz_support.hpp"
#include "handplan/planner/planning_space.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace handplan;
  try {
    // Placed in config/scenarios/ so that robot names and relative paths resolve as for a committed scenario.
    const io::ScenarioFile s = fuzz::scenario_from_text(fuzz::text_of(data, size), fuzz::config_dir() + "/scenarios/fuzz.json");
    const PlanningSpace space(s.robot.get());
    for (const io::GivenConfig* c : {&s.start, &s.goal}) {
      if (!io::range_violation(s, *c, "start").empty()) continue;
      if (!io::pmd_map_violation(s, *c, "start").empty()) continue;
      DofVector x;
      (void)space.from_joints(c->q, x);
    }
  } catch (const io::LoadError&) {
  }
  return 0;
}
