// Shared by the libFuzzer targets (tests/fuzz/, docs/FUZZING.md): the input as
// text, the committed robots loaded once, and the rule every target checks --
// a loader either returns or throws io::LoadError (exit 2 or 3 in the
// programs); any other exception, a crash or a sanitizer report is a bug.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "robot_io.hpp"
#include "scenario_io.hpp"

namespace handplan::fuzz {

inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

inline std::string config_dir() { return HANDPLAN_FUZZ_CONFIG_DIR; }

// A committed robot, loaded once per process.
struct CachedRobot {
  std::unique_ptr<RobotModel> model;
  io::RobotInfo info;
};
inline const CachedRobot& committed_robot(const std::string& name) {
  static std::map<std::string, CachedRobot> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    CachedRobot r;
    r.model = io::load_robot(config_dir() + "/robots/" + name + ".json", &r.info);
    it = cache.emplace(name, std::move(r)).first;
  }
  return it->second;
}

// Scenarios name committed robots: copy those from the cache, load others.
inline io::RobotLoader caching_robot_loader() {
  return [](const std::string& path, io::RobotInfo* info) -> std::unique_ptr<RobotModel> {
    for (const char* name : {"sah_arm3", "sah_tx90"}) {
      if (path == config_dir() + "/robots/" + name + ".json") {
        const CachedRobot& r = committed_robot(name);
        if (info != nullptr) *info = r.info;
        return std::make_unique<RobotModel>(*r.model);
      }
    }
    return io::load_robot(path, info);
  };
}

// A scenario in memory, as the programs load it (robots from the cache).
inline io::ScenarioFile scenario_from_text(const std::string& text, const std::string& name) {
  return io::scenario_from_json(io::parse_json_text(text, name), name, caching_robot_loader());
}

}  // namespace handplan::fuzz
