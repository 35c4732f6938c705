// Fuzz target: `--set KEY=VALUE` overrides. The first byte picks a shipped scene; the rest is
// one override per line, applied to that scene as `zerog run SCENE --set ...` would.
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <sstream>

#include "fuzz_common.hpp"

namespace {

struct Base {
  std::string name, text;
};

const std::vector<Base>& Bases() {
  static const std::vector<Base> bases = [] {
    std::vector<Base> b;
    for (const char* stem : {"hover", "capture_tumble", "probe_impact", "thrust_stand",
                             "cage_rotation", "free_drift"}) {
      const std::string name = zerog::fuzz::ScenesDir() + "/" + stem + ".yaml";
      std::ifstream in(name);
      std::stringstream text;
      text << in.rdbuf();
      if (!in) zerog::fuzz::Finding("cannot read " + name);
      b.push_back({name, text.str()});
    }
    return b;
  }();
  return bases;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const Base& base = Bases()[data[0] % Bases().size()];
  std::vector<std::string> overrides;
  const std::string rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  std::istringstream lines(rest);
  for (std::string line; std::getline(lines, line);) overrides.push_back(line);
  try {
    zerog::fuzz::CheckEcho(zerog::LoadSceneFromString(base.text, base.name, overrides), base.name);
  } catch (const zerog::SceneError&) {
  }
  return 0;
}
