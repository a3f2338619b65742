// libFuzzer target for the scenario loader: any bytes must either load into a scenario whose
// track can be built, or raise InputError. Anything else (a crash, another exception, a
// sanitizer report) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "simcar/run/run.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const simcar::Scenario s = simcar::parse_scenario(text, "fuzz", {});
    const simcar::Prepared p(s);  // track, car and model: validation at the door
    (void)p;
  } catch (const simcar::InputError&) {}
  return 0;
}
