// Fuzz target: a scene file's text (LoadSceneFromString), as if it were scenes/fuzz_input.yaml.
#include <cstddef>
#include <cstdint>

#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string name = zerog::fuzz::ScenesDir() + "/fuzz_input.yaml";
  try {
    zerog::fuzz::CheckEcho(zerog::LoadSceneFromString(text, name), name);
  } catch (const zerog::SceneError&) {
  }
  return 0;
}
