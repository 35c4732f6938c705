#include "sim/scene/scene.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <optional>

#include "meshed_arm.hpp"
#include "sim/run.hpp"
#include "test_util.hpp"

namespace zerog {
namespace {

std::string ErrorOf(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  try {
    LoadSceneFromString(yaml, "s.yaml", sets);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

TEST(Scene, ErrorsNameFileLineKeyAndValue) {
  EXPECT_EQ(ErrorOf("duration_s: 1\ndrone:\n  airframe:\n    mass_kg: -0.5\n"),
            "s.yaml:4: drone.airframe.mass_kg: '-0.5' must be > 0");
  EXPECT_EQ(ErrorOf("duration_s: 1\nphysics:\n  dtt_s: 0.001\n"),
            "s.yaml:3: physics.dtt_s: unknown key");
  EXPECT_EQ(ErrorOf("physics:\n  dt_s: fast\n"), "s.yaml:2: physics.dt_s: 'fast' is not a number");
  EXPECT_EQ(ErrorOf("physics:\n  dt_s: 0\n"),
            "s.yaml:2: physics.dt_s: '0' must be in [1e-05, 0.01]");
  EXPECT_EQ(ErrorOf("duration_s: .nan\n"), "s.yaml:1: duration_s: '.nan' must be finite");
  EXPECT_EQ(ErrorOf("sensors:\n  enabled: maybe\n"),
            "s.yaml:2: sensors.enabled: 'maybe' is not a boolean (true or false)");
  EXPECT_EQ(ErrorOf("drone:\n  airframe:\n    inertia_kg_m2: [1, 2]\n"),
            "s.yaml:3: drone.airframe.inertia_kg_m2: '[1, 2]' must be a list of 3 numbers");
  EXPECT_EQ(ErrorOf("control:\n  feedforward_model: magic\n"),
            "s.yaml:2: control.feedforward_model: 'magic' is not one of: paper, lag_compensated");
  EXPECT_EQ(
      ErrorOf("script:\n  - {t_s: 1, mode: hover}\n"),
      "s.yaml:2: script.0.mode: 'hover' is not one of: open_loop, position, attitude, emulate");
}

TEST(Scene, NonPhysicalInertiaIsRejected) {
  // Violates the triangle inequality: no rigid body has these principal moments.
  EXPECT_EQ(ErrorOf("drone:\n  airframe:\n    inertia_kg_m2: [1e-3, 1e-3, 5e-3]\n"),
            "s.yaml:3: drone.airframe.inertia_kg_m2: '[1e-3, 1e-3, 5e-3]' principal moments "
            "violate the triangle inequality (not a rigid body)");
  // Physical in total, but smaller than what the rings and cage alone need.
  EXPECT_NE(ErrorOf("drone:\n  airframe:\n    inertia_kg_m2: [1e-3, 1e-3, 1.5e-3]\n")
                .find("rings and cage take more inertia than the vehicle has"),
            std::string::npos);
}

TEST(Scene, RatesMustDivideThePhysicsRate) {
  EXPECT_NE(ErrorOf("sensors:\n  mocap:\n    rate_hz: 120\n").find("sensors.mocap.rate_hz"),
            std::string::npos);
}

TEST(Scene, SetOverridesAndNamesTheCommandLine) {
  const SceneSpec s = LoadSceneFromString("duration_s: 1\n", "s.yaml",
                                          {"drone.airframe.mass_kg=0.9", "sensors.enabled=false",
                                           "drone.airframe.inertia_kg_m2=[4e-3, 5e-3, 7e-3]"});
  EXPECT_DOUBLE_EQ(s.drone.airframe.mass_kg, 0.9);
  EXPECT_FALSE(s.sensors.enabled);
  EXPECT_DOUBLE_EQ(s.drone.airframe.inertia_kg_m2[2], 7e-3);
  EXPECT_EQ(ErrorOf("duration_s: 1\n", {"drone.airframe.mass_kg=-1"}),
            "--set drone.airframe.mass_kg=-1: drone.airframe.mass_kg: '-1' must be > 0");
  EXPECT_EQ(ErrorOf("duration_s: 1\n", {"drone.wings=2"}),
            "--set drone.wings=2: drone.wings: unknown key");
  EXPECT_EQ(ErrorOf("duration_s: 1\n", {"duration_s"}), "--set duration_s: expected KEY=VALUE");
  // List entries are reachable by index.
  const SceneSpec t = LoadSceneFromString("script:\n  - {t_s: 1}\n", "s.yaml", {"script.0.t_s=2"});
  EXPECT_DOUBLE_EQ(t.script[0].t_s, 2.0);
}

TEST(Scene, EchoReadsBackToTheSameScene) {
  for (const char* name : {"hover.yaml", "cage_rotation.yaml", "thrust_stand.yaml"}) {
    const SceneSpec a = LoadScene(test::ScenePath(name));
    const std::string echo = SceneToYaml(a);
    const SceneSpec b = LoadSceneFromString(echo, "echo.yaml");
    EXPECT_EQ(SceneToYaml(b), echo) << name;
  }
}

}  // namespace
}  // namespace zerog

namespace zerog {
namespace {

TEST(SceneExtends, TheChildsKeysOverTheBase) {
  // capture_tumble extends capture_static: its own target, the base's arm and contact.
  const SceneSpec base = LoadScene(test::ScenePath("capture_static.yaml"));
  const SceneSpec s = LoadScene(test::ScenePath("capture_tumble.yaml"));
  EXPECT_EQ(s.name, "capture_tumble");
  EXPECT_DOUBLE_EQ(s.target.velocity_m_s[0], 0.02);
  EXPECT_DOUBLE_EQ(s.target.mass_kg, base.target.mass_kg);  // mapping merged key by key
  EXPECT_TRUE(s.arm.enabled);
  EXPECT_DOUBLE_EQ(s.contact.damping_Ns_m, base.contact.damping_Ns_m);
  EXPECT_EQ(s.script.size(), 2u);  // a list replaces the base's whole
  EXPECT_DOUBLE_EQ((*s.script[0].position_m)[0], -0.15);
}

// A base's file paths are its own folder's: a user's scene in another folder extending the
// shipped capture_panda gets the shipped URDF, and a path the child writes stays the child's.
TEST(SceneExtends, TheBasesPathsAreRelativeToTheBase) {
  test::ScratchDir dir("scene_extends_paths");
  const std::string panda = test::ScenePath("capture_panda.yaml");
  const SceneSpec s = LoadSceneFromString("extends: " + panda + "\nname: mine\n",
                                          (dir.path() / "mine.yaml").string());
  EXPECT_EQ(s.arm.urdf, (std::filesystem::path(ZEROG_SOURCE_DIR) / "arm/models/panda/panda.urdf")
                            .lexically_normal()
                            .string());
  try {
    LoadSceneFromString("extends: " + panda + "\narm:\n  urdf: mine.urdf\n",
                        (dir.path() / "mine.yaml").string());
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find((dir.path() / "mine.urdf").string()), std::string::npos)
        << e.what();
  }
}

TEST(SceneExtends, ErrorsNameTheFileTheyAreIn) {
  const std::string dir = std::string(ZEROG_SOURCE_DIR) + "/scenes/";
  try {
    LoadSceneFromString("extends: capture_static.yaml\ntarget:\n  mass_kg: -1\n",
                        dir + "child.yaml");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("child.yaml:3: target.mass_kg: '-1'"), std::string::npos)
        << e.what();
  }
  try {
    LoadSceneFromString("extends: missing.yaml\n", dir + "child.yaml");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("child.yaml:1: extends: 'missing.yaml'"),
              std::string::npos)
        << e.what();
  }
}

TEST(Scene, AListOrMappingAsAKeyIsAnError) {
  // From the fuzz target tests/fuzz/set_fuzz.cpp (corpus/set/crash_map_as_key.txt): a key that
  // is not a plain name escaped as yaml-cpp's "bad conversion", without file, line or key.
  EXPECT_EQ(ErrorOf("? [a, b]\n: 1\n"), "s.yaml:1: (top level): '[a, b]' is not a key");
  EXPECT_NE(ErrorOf("", {"target={mass_kg^ue}: 2}"}).find("target: '{mass_kg^ue: ~}' is not a key"),
            std::string::npos)
      << ErrorOf("", {"target={mass_kg^ue}: 2}"});
  // The same below an `extends:`, where the child's keys are merged over the base's.
  const std::string dir = std::string(ZEROG_SOURCE_DIR) + "/scenes/";
  try {
    LoadSceneFromString("extends: hover.yaml\ndrone:\n  ? [x]\n  : 1\n", dir + "child.yaml");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("drone: '[x]' is not a key"), std::string::npos)
        << e.what();
  }
}

TEST(SceneExtends, ACycleIsAnErrorNotEndlessRecursion) {
  // Found by reading the code for the fuzz target: the base's own check restarted the depth
  // count at 0, so a scene that extends itself recursed until the stack ran out.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "zerog_extends_cycle";
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir / "a.yaml") << "extends: b.yaml\n";
    std::ofstream(dir / "b.yaml") << "extends: a.yaml\n";
  }
  try {
    LoadScene((dir / "a.yaml").string());
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("more than 8 levels of extends (a cycle?)"),
              std::string::npos)
        << e.what();
  }
}

TEST(Scene, AYamlAliasCycleIsAnErrorNotAStackOverflow) {
  // From the fuzz target tests/fuzz/scene_fuzz.cpp (corpus/scene/crash_alias_cycle.yaml): an
  // alias inside the node it names is a cycle in yaml-cpp's tree, and the key check recursed
  // around it until the stack overflowed. In a scene, in a --set value, and nested too deep.
  EXPECT_EQ(ErrorOf("a: &x [1, *x]\nb: *x\n"),
            "s.yaml:1: a YAML alias names a node that contains it");
  EXPECT_NE(ErrorOf("", {"target=&y {a: *y}"}).find("a YAML alias names a node that contains it"),
            std::string::npos)
      << ErrorOf("", {"target=&y {a: *y}"});
  EXPECT_NE(ErrorOf("a: " + std::string(70, '[') + std::string(70, ']') + "\n")
                .find("nested deeper than 64 levels"),
            std::string::npos);
  // An alias that names another branch is still a plain repetition.
  EXPECT_EQ(ErrorOf("a: &z [1, 2]\nb: *z\n").find("alias"), std::string::npos);
}

TEST(Scene, AFileThatIsNotARegularFileIsAnErrorNotAHang) {
  // /dev/zero never ends: reading it as a base scene, an arm's URDF or a scene filled memory.
  // Named through links with the extensions a base scene and a URDF must have.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "zerog_special";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::filesystem::create_symlink("/dev/zero", dir / "zero.yaml");
  std::filesystem::create_symlink("/dev/zero", dir / "zero.urdf");
  const std::string base = (dir / "zero.yaml").string(), urdf = (dir / "zero.urdf").string();
  EXPECT_EQ(ErrorOf("extends: " + base + "\n"),
            "s.yaml:1: extends: '" + base + "' not a regular file");
  EXPECT_NE(ErrorOf("", {"drone.fixture.enabled=true", "arm.enabled=true", "arm.urdf=" + urdf})
                .find("arm.urdf: '" + urdf + "': not a regular file"),
            std::string::npos);
  EXPECT_THROW(LoadScene("/dev/zero"), SceneError);
}

// Paths from a scene stay what they are for: a base scene is a scene file (any other file would
// be parsed and its first key echoed in the message), a camera's name is a file name inside the
// output folder, never a path out of it.
TEST(Scene, PathsFromASceneAreConfined) {
  EXPECT_EQ(ErrorOf("extends: /etc/passwd\n"),
            "s.yaml:1: extends: '/etc/passwd' is not a scene file (a base scene ends in .yaml or "
            ".yml)");
  for (const char* name : {"../x/report", "/tmp/report", "..", "a b"}) {
    EXPECT_NE(ErrorOf(std::string("render:\n  cameras:\n    - {name: '") + name +
                      "', position_m: [1, 1, 1], look_at_m: [0, 0, 1]}\n")
                  .find("render.cameras.0.name: '" + std::string(name) + "' must be a name of"),
              std::string::npos)
        << name;
  }
  EXPECT_EQ(ErrorOf("render:\n  cameras:\n    - {name: side.view-2, position_m: [1, 1, 1], "
                    "look_at_m: [0, 0, 1]}\n"),
            "");
  EXPECT_NE(
      ErrorOf("", {"drone.fixture.enabled=true", "arm.enabled=true", "arm.urdf=panda.urdf.xacro"})
          .find("is a xacro macro file: expand it first"),
      std::string::npos);
}

// An arm of mesh links: arm.package_path is from the scene's folder, the URDF's own meshes from
// the URDF's; a missing mesh is blamed on arm.urdf's line, with every link that lacks one.
TEST(Scene, AMeshedArmLoadsThroughItsPackagePathAndNamesEveryMissingMesh) {
  test::ScratchDir dir("scene_meshed");
  const test::MeshedArmFiles arm = test::WriteMeshedArm(dir.path());
  const std::filesystem::path scene = dir.path() / "scene.yaml";
  test::WriteText(scene,
                  "drone:\n  fixture:\n    enabled: true\narm:\n  enabled: true\n"
                  "  package_path: [src]\n  urdf: robot/meshed_arm7.urdf\n");
  const SceneSpec s = LoadScene(scene.string());
  ASSERT_EQ(s.arm.package_path.size(), 1u);
  EXPECT_EQ(s.arm.package_path[0], arm.package_root.string());
  EXPECT_EQ(s.arm.urdf, arm.urdf.string());

  std::filesystem::remove(arm.package_root / "meshed_arm7/meshes/cylinder0.stl");
  std::filesystem::remove(arm.urdf.parent_path() / "meshes/cylinder3.obj");
  try {
    LoadScene(scene.string());
    FAIL();
  } catch (const SceneError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(scene.string() + ":7: arm: '" + arm.urdf.string() + "': 2 problems:", 0),
              0u)
        << what;
    EXPECT_NE(what.find(arm.urdf.string() +
                        ":16: link 'base_link' collision 1: mesh "
                        "'package://meshed_arm7/meshes/cylinder0.stl' not found; "
                        "looked in " +
                        (arm.package_root / "meshed_arm7/meshes/cylinder0.stl").string() +
                        " (arm.package_path)"),
              std::string::npos)
        << what;
    EXPECT_NE(
        what.find("link 'upper_boom_link' collision 1: mesh 'meshes/cylinder3.obj' not found"),
        std::string::npos)
        << what;
  }
}

// Initial joints outside their limits: every one of them, with its value and its limits.
TEST(Scene, InitialJointsOutsideTheirLimitsAreAllNamedWithValuesAndLimits) {
  const std::string e = ErrorOf(
      "drone:\n  fixture:\n    enabled: true\narm:\n  enabled: true\n"
      "  initial_joints_deg: [300, -45, -58, 135.5, -92.5, -43.5, -280]\n");
  EXPECT_EQ(e,
            "s.yaml:6: arm: 'space_arm7': initial_joints_deg starts outside the joint limits: "
            "joint 'shoulder_roll' at 300 deg, limits [-269.978, 269.978] deg; joint 'wrist_roll' "
            "at -280 deg, limits [-269.978, 269.978] deg (`zerog arm check` with a pose inside "
            "them suggests one that faces the target)");
}

// Every real-valued key has a ceiling from its unit, past anything a lab reaches: the values
// that passed validation and then aborted the process inside FCL (1e308) are refused by name.
TEST(Scene, EveryNumberIsBoundedByWhatIsPhysical) {
  EXPECT_EQ(ErrorOf("arm:\n  gripper:\n    finger_thickness_m: 1.0e308\n"),
            "s.yaml:3: arm.gripper.finger_thickness_m: '1.0e308' is past what the testbed "
            "simulates: must be in (0, 100] (the bound of every key in m)");
  EXPECT_NE(ErrorOf("", {"arm.position_gain_1_s=1e308"}).find("must be in [0, 1e+06]"),
            std::string::npos);
  // A key whose own check is tighter keeps it.
  EXPECT_EQ(ErrorOf("physics:\n  dt_s: 1.0e-12\n"),
            "s.yaml:2: physics.dt_s: '1.0e-12' must be in [1e-05, 0.01]");
  // The step count: finite, and reported before anything runs (it once overflowed to 0 steps).
  EXPECT_EQ(ErrorOf("duration_s: 900000\n"),
            "s.yaml:1: duration_s: '900000' must be at most 100000000 physics steps of "
            "physics.dt_s (28 h at 1 kHz)");
  EXPECT_NE(ErrorOf("arm:\n  sensing:\n    window_s: 1000\n    rate_hz: 1000\n")
                .find("window_s: '1000' times rate_hz must be at most 100000 samples"),
            std::string::npos);
}

TEST(Scene, TextIsCheckedAsText) {
  EXPECT_EQ(ErrorOf("name: ab\xFF"
                    "cd\n"),
            "s.yaml:1: name: is not valid UTF-8 text");  // a raw byte 0xFF: never UTF-8
  EXPECT_EQ(ErrorOf("name: caf\u00e9\n"), "");           // UTF-8 is welcome
  EXPECT_EQ(ErrorOf("duration_s: 1\nseed: 2\nduration_s: 3\n"),
            "s.yaml:3: duration_s: duplicate key (first on line 1)");
  EXPECT_EQ(ErrorOf("drone:\n  airframe: {mass_kg: 1, mass_kg: 2}\n"),
            "s.yaml:2: mass_kg: duplicate key (first on line 2)");
  const std::filesystem::path p = std::filesystem::temp_directory_path() / "zerog_comments.yaml";
  std::ofstream(p) << "# only a comment\n\n";
  try {
    LoadScene(p.string());
    ADD_FAILURE() << "a scene file with no keys ran a default trial";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("holds no keys"), std::string::npos) << e.what();
  }
}

// `check` refuses what building the trial would: each of these once passed check and failed
// only when the trial was built (no file, no line). Each is now a scene error at its key's line;
// and what the scene loader accepts, a trial is built from and runs.
TEST(Scene, CheckAndRunAgree) {
  const std::string arm = "drone:\n  fixture: {enabled: true}\narm:\n  enabled: true\n";
  EXPECT_EQ(ErrorOf("sensors:\n  force_torque:\n    rate_hz: 333\n"),
            "s.yaml:3: sensors.force_torque.rate_hz = 333.000000 Hz does not divide the physics "
            "rate 1000.000000 Hz");
  EXPECT_EQ(ErrorOf(arm + "  control_rate_hz: 333\n"),
            "s.yaml:5: arm.control_rate_hz = 333.000000 Hz does not divide the physics rate "
            "1000.000000 Hz");
  EXPECT_EQ(ErrorOf("physics: {dt_s: 0.0005}\n", {"log.rate_hz=3000"}),
            "--set log.rate_hz=3000: log.rate_hz = 3000.000000 Hz does not divide the physics "
            "rate 2000.000000 Hz");
  // A rate left at its default is blamed on the step it does not divide.
  EXPECT_EQ(ErrorOf("duration_s: 1\nphysics:\n  dt_s: 0.003\n"),
            "s.yaml:3: sensors.imu.rate_hz = 1000.000000 Hz does not divide the physics rate "
            "333.333333 Hz");
  for (const std::vector<std::string>& sets : std::vector<std::vector<std::string>>{
           {"sensors.force_torque.rate_hz=500"},
           {"arm.control_rate_hz=500"},
           {"physics.dt_s=0.0005", "sensors.force_torque.rate_hz=400"},
           {"physics.dt_s=0.002"}}) {
    std::vector<std::string> all = {"duration_s=0.05"};
    all.insert(all.end(), sets.begin(), sets.end());
    std::optional<SceneSpec> scene;
    try {
      scene = LoadScene(test::ScenePath("capture_static.yaml"), all);
    } catch (const SceneError&) {
      continue;  // refused by check: fine, as long as it is refused there
    }
    EXPECT_NO_THROW(RunScene(*scene, RunMode::kEmulated, std::nullopt)) << sets[0];
  }
}

}  // namespace
}  // namespace zerog
