// handplan validate on scenario 1: read the path, check its ends as the
// command does, then validate it densely. The resolution comes from the
// input's first byte (0.002 .. 0.5, and every 16th input 1e-12, which must be
// refused, not run), so that long and far-out paths stay fast to fuzz.
#include <cmath>

#include "fuzz_support.hpp"
#include "result_io.hpp"
#include "validate_path.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace handplan;
  static const io::ScenarioFile scenario =
      io::load_scenario(fuzz::config_dir() + "/scenarios/iros09-scenario1.json");
  if (size == 0) return 0;
  const double resolution = data[0] % 16 == 15 ? 1e-12 : 0.002 * std::pow(2.0, data[0] % 8);
  try {
    const std::vector<DofVector> path = io::result_path_from_json(
        io::parse_json_text(fuzz::text_of(data + 1, size - 1), "fuzz_validate.json"), "fuzz_validate.json", scenario);
    static io::PathValidator validator(*scenario.robot, *scenario.scene);
    const io::PathCheck check = validator.check(path, resolution);
    // Valid means every sample the resolution demands was taken.
    if (check.valid) {
      const std::int64_t demanded = io::validate_sample_count(*scenario.robot, path, resolution);
      if (demanded < 0 || check.samples != demanded) __builtin_trap();
    }
  } catch (const io::LoadError&) {
  }
  return 0;
}
