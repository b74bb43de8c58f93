// Limits files (handplan-limits/1) for sah_arm3.
#include "fuzz_support.hpp"
#include "limits_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace handplan;
  const auto& base = fuzz::committed_robot("sah_arm3");
  try {
    (void)io::limits_from_json(io::parse_json_text(fuzz::text_of(data, size), "fuzz_limits.json"), "fuzz_limits.json",
                               *base.model);
  } catch (const io::LoadError&) {
  }
  return 0;
}
