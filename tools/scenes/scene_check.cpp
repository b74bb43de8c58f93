// scene_check: the properties every committed scene has (tests/tools/test_scenes.cpp
// asserts them): start and goal valid, the direct start -> goal motion colliding
// at the scenario's edge resolution. Prints one line per scenario; exit 0 when
// every scenario has both properties, 1 otherwise, 2 for a file that does not load.
//   scene_check SCENARIO.json...
#include <CLI/CLI.hpp>

#include <cstdio>

#include "scene_checks.hpp"

using namespace handplan;

int main(int argc, char** argv) {
  CLI::App app{"Check scenes: start and goal valid, the direct motion colliding"};
  std::vector<std::string> files;
  app.add_option("scenarios", files, "Scenario files")->required();
  CLI11_PARSE(app, argc, argv);
  int code = 0;
  for (const auto& f : files) {
    try {
      const io::ScenarioFile s = io::load_scenario(f);
      scenes::SceneProbe probe(s);
      const auto st = probe.start();
      const auto go = probe.goal();
      std::printf("%s (%s, %d obstacles):\n  start %s%s\n  goal  %s%s\n", s.name.c_str(), s.robot->name.c_str(),
                  s.scene->count, st.valid ? "valid" : "INVALID: ", st.problem.c_str(), go.valid ? "valid" : "INVALID: ",
                  go.problem.c_str());
      if (!st.valid || !go.valid) {
        code = 1;
        continue;
      }
      const auto d = probe.direct();
      std::printf("  direct motion at resolution %g: %s%s (t = %.3f, %ld checks)\n", probe.resolution(),
                  d.collides ? "collides: " : "FREE", d.contact.c_str(), d.t, d.checks);
      if (!d.collides) code = 1;
    } catch (const io::LoadError& e) {
      std::fprintf(stderr, "scene_check: %s\n", e.what());
      return 2;
    }
  }
  return code;
}
