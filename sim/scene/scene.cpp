#include "sim/scene/scene.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "arm/arm_model.hpp"
#include "robot/sensors.hpp"
#include "sim/scene/yaml_archive.hpp"

namespace zerog {

namespace {

// "file:line" of a dotted key's node ("sensors.imu.rate_hz"), or the file alone; the `--set`
// that set the key (or a section above it), when one did.
std::string WhereDotted(const YAML::Node& root, const std::string& dotted,
                        const YamlSource& source) {
  for (const auto& [k, origin] : source.overrides) {
    if (k == dotted || dotted.rfind(k + ".", 0) == 0) return origin;
  }
  YAML::Node n = root;
  for (std::size_t start = 0;;) {
    const auto dot = dotted.find('.', start);
    const std::string part = dotted.substr(start, dot - start);
    if (!n.IsMap() || !n[part]) return source.file;
    n = n[part];
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return source.file + ":" + std::to_string(n.Mark().line + 1);
}

// A path a scene names, as the program reads it: relative to the folder of the file that names
// it, made absolute; normalised; empty stays empty (no file).
std::string Anchored(const std::string& p, const std::filesystem::path& dir) {
  if (p.empty()) return p;
  std::filesystem::path path(p);
  if (path.is_relative()) path = std::filesystem::absolute(dir / path);
  return path.lexically_normal().string();
}

// The arm's URDF must load, and the initial joints must fit it: checked at load time so that
// a bad arm is a scene error, not a failure in the middle of a batch.
void CheckArm(const YAML::Node& root, SceneSpec& scene, const YamlSource& source,
              const std::filesystem::path& scene_dir) {
  ArmSpec& arm = scene.arm;
  if (!arm.enabled) return;
  std::string xml = ShippedArmUrdf();
  if (!arm.urdf.empty()) {
    arm.urdf = Anchored(arm.urdf, scene_dir);
    const std::string kind = std::filesystem::path(arm.urdf).extension().string();
    if (kind == ".xacro") {
      throw SceneError(WhereDotted(root, "arm.urdf", source) + ": arm.urdf: '" + arm.urdf +
                       "' is a xacro macro file: expand it first (xacro FILE > arm.urdf) and "
                       "name the .urdf");
    }
    if (kind != ".urdf" && kind != ".xml") {
      throw SceneError(WhereDotted(root, "arm.urdf", source) + ": arm.urdf: '" + arm.urdf +
                       "' is not a URDF file (it ends in .urdf or .xml)");
    }
    for (std::string& d : arm.package_path) d = Anchored(d, scene_dir);
    std::string why;
    if (!ReadTextFile(arm.urdf, &xml, &why)) {
      throw SceneError(WhereDotted(root, "arm.urdf", source) + ": arm.urdf: '" + arm.urdf +
                       "': " + why);
    }
  }
  const char* key = "arm.urdf";  // what an error is about: the description, then the joints
  try {
    const ArmModel model = LoadArmUrdf(
        xml, arm.urdf.empty() ? "space_arm7" : arm.urdf, arm.base_link, arm.tool_link,
        arm.urdf.empty() ? ResourcePaths{} : MakeResourcePaths(arm.urdf, arm.package_path));
    key = "arm.initial_joints_deg";
    if (static_cast<int>(arm.initial_joints_deg.size()) != model.dof()) {
      throw std::runtime_error("initial_joints_deg has " +
                               std::to_string(arm.initial_joints_deg.size()) + " values, the arm " +
                               std::to_string(model.dof()) + " joints");
    }
    // Every joint outside its limits, each with its value and limits, and where to find a pose
    // that fits.
    std::string outside;
    for (int i = 0; i < model.dof(); ++i) {
      const double q = DegToRad(arm.initial_joints_deg[i]);
      if (q < model.q_min_rad[i] || q > model.q_max_rad[i]) {
        outside += std::string(outside.empty() ? "" : "; ") + "joint '" + model.joint_names[i] +
                   "' at " + FormatNumber(arm.initial_joints_deg[i]) + " deg, limits [" +
                   FormatNumber(RadToDeg(model.q_min_rad[i])) + ", " +
                   FormatNumber(RadToDeg(model.q_max_rad[i])) + "] deg";
      }
    }
    if (!outside.empty()) {
      throw std::runtime_error("initial_joints_deg starts outside the joint limits: " + outside +
                               " (`zerog arm check` with a pose inside them suggests one that "
                               "faces the target)");
    }
    key = "arm.self_collision.exclude";
    for (const std::string& pair : arm.self_collision.exclude) {
      const auto split = ExcludedPair(pair);
      const auto known = [&](const std::string& name) {
        return name == "base" || name == "finger0" || name == "finger1" ||
               std::find(model.link_names.begin(), model.link_names.end(), name) !=
                   model.link_names.end();
      };
      if (!split || !known(split->first) || !known(split->second)) {
        std::string names = "base, finger0, finger1";
        for (const std::string& l : model.link_names) names += ", " + l;
        throw std::runtime_error("self_collision.exclude: '" + pair +
                                 "' is not 'link_a:link_b' of the arm's bodies (" + names + ")");
      }
    }
  } catch (const std::runtime_error& e) {
    throw SceneError(WhereDotted(root, key, source) + ": arm: '" +
                     (arm.urdf.empty() ? std::string("space_arm7") : arm.urdf) + "': " + e.what());
  }
}

SceneSpec Parse(YAML::Node root, YamlSource source, const std::vector<std::string>& overrides,
                const std::filesystem::path& scene_dir) {
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  for (const auto& o : overrides) ApplyOverride(root, o, &source);
  SceneSpec scene;
  YamlReader reader(root, "", &source);
  Visit(reader, scene);
  reader.Finish();

  // Rates must divide the physics rate: checked here, for every rate a trial steps at, so that
  // `check` refuses what building the trial would, with the key's line.
  const double dt = scene.physics.dt_s;
  std::vector<std::pair<const char*, double>> rates = {
      {"sensors.imu.rate_hz", scene.sensors.imu.rate_hz},
      {"sensors.mocap.rate_hz", scene.sensors.mocap.rate_hz},
      {"sensors.force_torque.rate_hz", scene.sensors.force_torque.rate_hz},
      {"control.rates.position_hz", scene.control.rates.position_hz},
      {"control.rates.attitude_hz", scene.control.rates.attitude_hz},
      {"control.rates.rate_hz", scene.control.rates.rate_hz},
      {"log.rate_hz", scene.log.rate_hz}};
  if (scene.arm.enabled) {
    rates.push_back({"arm.control_rate_hz", scene.arm.control_rate_hz});
    rates.push_back({"arm.sensing.rate_hz", scene.arm.sensing.rate_hz});
  }
  for (const auto& [key, hz] : rates) {
    try {
      StepsPerSample(hz, dt, key);
    } catch (const std::invalid_argument& e) {
      // Blamed on the rate where it was written, else on the step that it does not divide.
      std::string where = WhereDotted(root, key, source);
      if (where == source.file) where = WhereDotted(root, "physics.dt_s", source);
      throw SceneError(where + ": " + e.what());
    }
  }
  CheckArm(root, scene, source, scene_dir);
  return scene;
}

}  // namespace

namespace {

// The child's keys over the base's: mappings merge key by key, anything else (numbers, lists
// such as the script) replaces the base's value whole.
// The child's own nodes are kept (not cloned) so that their line numbers reach the messages.
YAML::Node Merge(const YAML::Node& base, const YAML::Node& child) {
  if (!base.IsMap() || !child.IsMap()) return child;
  YAML::Node out = YAML::Clone(base);
  for (const auto& kv : child) {
    if (!kv.first.IsScalar()) {  // not a key of any scene: kept for the reader to report
      out.force_insert(kv.first, kv.second);
      continue;
    }
    const std::string k = kv.first.Scalar();
    if (out[k] && out[k].IsMap() && kv.second.IsMap()) {
      out[k] = Merge(out[k], kv.second);
    } else {
      out[k] = kv.second;
    }
  }
  return out;
}

YAML::Node ParseText(const std::string& yaml, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw SceneError(name + ":" + std::to_string(e.mark.line + 1) +
                     ": YAML syntax error: " + e.msg);
  }
  CheckDuplicateKeys(root, name);
  return root;
}

SceneSpec LoadSceneText(const std::string& yaml, const std::string& name,
                        const std::vector<std::string>& overrides, int depth);

// A base scene's file paths are relative to the base's own folder, not to the folder of the
// scene that extends it: they are made absolute before the two merge (the line of each stays
// the base's, for messages).
void AnchorPaths(YAML::Node root, const std::filesystem::path& dir) {
  if (!root.IsMap() || !root["arm"] || !root["arm"].IsMap()) return;
  YAML::Node arm = root["arm"];
  if (arm["urdf"] && arm["urdf"].IsScalar()) arm["urdf"] = Anchored(arm["urdf"].Scalar(), dir);
  if (arm["package_path"] && arm["package_path"].IsSequence()) {
    for (std::size_t i = 0; i < arm["package_path"].size(); ++i) {
      YAML::Node entry = arm["package_path"][i];
      if (entry.IsScalar()) arm["package_path"][i] = Anchored(entry.Scalar(), dir);
    }
  }
}

// `extends: base.yaml` (relative to the scene file): the base must be a valid scene on its own
// (its errors name its own file and lines), and the scene is the base with these keys over it.
// `depth` counts the files above this one, so that a cycle is an error, not endless recursion.
YAML::Node ResolveExtends(YAML::Node root, const std::string& name, int depth) {
  if (!root.IsMap() || !root["extends"]) return root;
  const YAML::Node ext = root["extends"];
  const std::string where = name + ":" + std::to_string(ext.Mark().line + 1) + ": extends";
  if (!ext.IsScalar()) throw SceneError(where + ": expected the path of a base scene");
  if (depth > 8) throw SceneError(where + ": more than 8 levels of extends (a cycle?)");
  std::filesystem::path base(ext.as<std::string>());
  if (base.is_relative()) base = std::filesystem::path(name).parent_path() / base;
  // Only scene files: any other file would be parsed and its first key echoed in the error.
  const std::string kind = base.extension().string();
  if (kind != ".yaml" && kind != ".yml") {
    throw SceneError(where + ": '" + ext.as<std::string>() +
                     "' is not a scene file (a base scene ends in .yaml or .yml)");
  }
  std::string text, why;
  if (!ReadTextFile(base.string(), &text, &why))
    throw SceneError(where + ": '" + ext.as<std::string>() + "' " + why);
  const std::string base_name = base.lexically_normal().string();
  // The base's own chain resolved once, then the base checked as a scene by itself (loading it
  // whole and then resolving it again parsed each level twice: 2^depth parses).
  YAML::Node base_root = ResolveExtends(ParseText(text, base_name), base_name, depth + 1);
  Parse(YAML::Clone(base_root), YamlSource{base_name, {}}, {},
        std::filesystem::path(base_name).parent_path());
  AnchorPaths(base_root, std::filesystem::path(base_name).parent_path());
  root.remove("extends");
  if (!root["name"]) root["name"] = std::filesystem::path(name).stem().string();
  return Merge(base_root, root);
}

SceneSpec LoadSceneText(const std::string& yaml, const std::string& name,
                        const std::vector<std::string>& overrides, int depth) {
  YAML::Node root = ResolveExtends(ParseText(yaml, name), name, depth);
  SceneSpec s =
      Parse(root, YamlSource{name, {}}, overrides, std::filesystem::path(name).parent_path());
  if (s.name.empty()) s.name = std::filesystem::path(name).stem().string();
  return s;
}

}  // namespace

SceneSpec LoadSceneFromString(const std::string& yaml, const std::string& name_for_errors,
                              const std::vector<std::string>& overrides) {
  return LoadSceneText(yaml, name_for_errors, overrides, 0);
}

SceneSpec LoadScene(const std::string& path, const std::vector<std::string>& overrides) {
  std::string text, why;
  if (!ReadTextFile(path, &text, &why)) {
    throw SceneError(path + ": " +
                     (why == "cannot open the file" ? std::string("cannot open scene file") : why));
  }
  // A file with no keys at all (empty, or only comments) is a mistake, not a default trial.
  const YAML::Node root = ParseText(text, path);
  if (!root || root.IsNull()) {
    throw SceneError(path +
                     ": the scene file holds no keys (a scene needs at least one; "
                     "`zerog keys` lists them)");
  }
  return LoadSceneFromString(text, path, overrides);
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
