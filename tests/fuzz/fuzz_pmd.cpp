// The robot file's PMD block: published columns, the glove -> 13 DOF map,
// the completion of the basis (pmd_model_from_published), on sah_arm3's DOF.
#include "fuzz_support.hpp"
#include "pmd_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace handplan;
  const auto& base = fuzz::committed_robot("sah_arm3");
  try {
    auto robot = std::make_unique<RobotModel>(*base.model);
    robot->pmd = PmdModel{};
    const nlohmann::json doc = io::parse_json_text(fuzz::text_of(data, size), "fuzz_pmd.json");
    io::JsonObject pmd(doc, "fuzz_pmd.json", "pmd");
    io::load_pmd(pmd, *robot);
  } catch (const io::LoadError&) {
  }
  return 0;
}
