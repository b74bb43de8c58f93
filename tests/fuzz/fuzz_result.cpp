// Result files: the path as handplan validate reads it (scenario 1's robot
// and angle unit).
#include "fuzz_support.hpp"
#include "result_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace handplan;
  static const io::ScenarioFile scenario =
      io::load_scenario(fuzz::config_dir() + "/scenarios/iros09-scenario1.json");
  try {
    (void)io::result_path_from_json(io::parse_json_text(fuzz::text_of(data, size), "fuzz_result.json"),
                                    "fuzz_result.json", scenario);
  } catch (const io::LoadError&) {
  }
  return 0;
}
