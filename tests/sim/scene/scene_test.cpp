#include "sim/scene/scene.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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
  EXPECT_EQ(ErrorOf("physics:\n  dt_s: 0\n"), "s.yaml:2: physics.dt_s: '0' must be in [1e-05, 0.01]");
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

TEST(Scene, AFileThatIsNotARegularFileIsAnErrorNotAHang) {
  // /dev/zero never ends: reading it as a base scene, an arm's URDF or a scene filled memory.
  EXPECT_EQ(ErrorOf("extends: /dev/zero\n"), "s.yaml:1: extends: '/dev/zero' not a regular file");
  EXPECT_NE(ErrorOf("", {"drone.fixture.enabled=true", "arm.enabled=true", "arm.urdf=/dev/zero"})
                .find("arm.urdf: '/dev/zero': not a regular file"),
            std::string::npos);
  EXPECT_THROW(LoadScene("/dev/zero"), SceneError);
}

}  // namespace
}  // namespace zerog
