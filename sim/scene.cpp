#include "sim/scene.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "robot/sensors.hpp"
#include "sim/yaml_archive.hpp"

namespace zerog {

namespace {

SceneSpec Parse(YAML::Node root, YamlSource source, const std::vector<std::string>& overrides) {
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  for (const auto& o : overrides) ApplyOverride(root, o, &source);
  SceneSpec scene;
  YamlReader reader(root, "", &source);
  Visit(reader, scene);
  reader.Finish();

  // Rates must divide the physics rate: checked here so that the message names the key.
  const double dt = scene.physics.dt_s;
  const std::pair<const char*, double> rates[] = {
      {"sensors.imu.rate_hz", scene.sensors.imu.rate_hz},
      {"sensors.mocap.rate_hz", scene.sensors.mocap.rate_hz},
      {"control.rates.position_hz", scene.control.rates.position_hz},
      {"control.rates.attitude_hz", scene.control.rates.attitude_hz},
      {"control.rates.rate_hz", scene.control.rates.rate_hz},
      {"log.rate_hz", scene.log.rate_hz}};
  for (const auto& [key, hz] : rates) {
    try {
      StepsPerSample(hz, dt, key);
    } catch (const std::invalid_argument& e) {
      throw SceneError(source.file + ": " + e.what());
    }
  }
  return scene;
}

}  // namespace

SceneSpec LoadSceneFromString(const std::string& yaml, const std::string& name_for_errors,
                              const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw SceneError(name_for_errors + ":" + std::to_string(e.mark.line + 1) +
                     ": YAML syntax error: " + e.msg);
  }
  SceneSpec s = Parse(root, YamlSource{name_for_errors, {}}, overrides);
  if (s.name.empty()) s.name = std::filesystem::path(name_for_errors).stem().string();
  return s;
}

SceneSpec LoadScene(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw SceneError(path + ": cannot open scene file");
  std::stringstream text;
  text << in.rdbuf();
  return LoadSceneFromString(text.str(), path, overrides);
}

std::string SceneToYaml(const SceneSpec& scene) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  YamlWriter w(out);
  SceneSpec copy = scene;
  Visit(w, copy);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace zerog
