// The key reference is generated from the schema: docs/scene_keys.md must be what
// `zerog keys --markdown` prints (regenerate it with that command when a spec changes).
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "sim/scene/key_reference.hpp"

namespace zerog {
namespace {

const KeyRow* Find(const std::vector<KeyRow>& rows, const std::string& key) {
  for (const KeyRow& r : rows) {
    if (r.key == key) return &r;
  }
  return nullptr;
}

TEST(KeyReference, DocsMatchTheSchema) {
  const std::string path = std::string(ZEROG_SOURCE_DIR) + "/docs/scene_keys.md";
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in) << path;
  std::stringstream docs;
  docs << in.rdbuf();
  EXPECT_TRUE(docs.str() == KeysMarkdown())
      << path << " is out of date: regenerate it with `build/zerog keys --markdown > "
      << "docs/scene_keys.md`";
}

TEST(KeyReference, UnitsComeFromTheNamesSuffix) {
  EXPECT_EQ(UnitOfKey("approach_speed_m_s"), "m/s");
  EXPECT_EQ(UnitOfKey("stiffness_N_m"), "N/m");
  EXPECT_EQ(UnitOfKey("inertia_kg_m2"), "kg·m²");
  EXPECT_EQ(UnitOfKey("stall_torque_Nm"), "N·m");
  EXPECT_EQ(UnitOfKey("t_s"), "s");
  EXPECT_EQ(UnitOfKey("rate_hz"), "Hz");
  EXPECT_EQ(UnitOfKey("kd_xy_1_s"), "1/s");
  EXPECT_EQ(UnitOfKey("gyro_noise_rad_s_rt_hz"), "rad/s/√Hz");
  EXPECT_EQ(UnitOfKey("accel_bias_walk_m_s3_rt_hz"), "m/s³/√Hz");
  EXPECT_EQ(UnitOfKey("max_impulse_err_Ns"), "N·s");
  EXPECT_EQ(UnitOfKey("settle_band"), "—");
  EXPECT_EQ(UnitOfKey("m"), "—");  // a name, not a suffix
}

// A key whose last word is a unit has a unit: a new suffix must be added to UnitOfKey's table.
TEST(KeyReference, EveryKeyEndingInAUnitHasOne) {
  const std::set<std::string> words = {"m",  "s",  "kg", "N",  "Nm",  "J", "deg", "rad",
                                       "hz", "m2", "s2", "s3", "rad", "W", "Ns"};
  for (const auto& rows : {SceneKeys(), SweepKeys()}) {
    for (const KeyRow& r : rows) {
      const std::string name = r.key.substr(r.key.rfind('.') + 1);
      const auto last = name.rfind('_');
      if (last == std::string::npos || !words.count(name.substr(last + 1))) continue;
      EXPECT_NE(r.unit, "—") << r.key;
      // A spectral density is per root hertz, not the "hz" its name ends in.
      if (name.ends_with("_rt_hz")) {
        EXPECT_TRUE(r.unit.ends_with("/√Hz")) << r.key << " " << r.unit;
      }
    }
  }
}

TEST(KeyReference, ListsTypesDefaultsRangesAndRules) {
  const std::vector<KeyRow> scene = SceneKeys();
  const KeyRow* dt = Find(scene, "physics.dt_s");
  ASSERT_NE(dt, nullptr);
  EXPECT_EQ(dt->type, "number");
  EXPECT_EQ(dt->value, "0.001");
  EXPECT_EQ(dt->range, "in [1e-05, 0.01]");
  EXPECT_EQ(dt->unit, "s");
  const KeyRow* t = Find(scene, "script[].t_s");
  ASSERT_NE(t, nullptr);
  // ">= 0" in the schema, closed above by the physical bound of every key in s.
  EXPECT_EQ(t->range, "in [0, 1e+06]");
  const KeyRow* mode = Find(scene, "script[].mode");
  ASSERT_NE(mode, nullptr);
  EXPECT_EQ(mode->type.rfind("optional enum (", 0), 0u) << mode->type;
  EXPECT_EQ(mode->value, "unset");
  const KeyRow* script = Find(scene, "script");
  ASSERT_NE(script, nullptr);
  EXPECT_EQ(script->type, "list");
  EXPECT_NE(script->rules.find("entries must be in order of t_s"), std::string::npos);
  const KeyRow* rotor = Find(scene, "faults[].rotor");
  ASSERT_NE(rotor, nullptr);
  EXPECT_EQ(rotor->range, "in [1, 4]");
  ASSERT_NE(Find(scene, "drone.airframe.mass_kg"), nullptr);
  EXPECT_EQ(Find(scene, "seed")->type, "integer");

  const std::vector<KeyRow> sweep = SweepKeys();
  const KeyRow* steps = Find(sweep, "grid[].range.steps");
  ASSERT_NE(steps, nullptr);
  EXPECT_EQ(steps->type, "optional integer");
  EXPECT_NE(steps->rules.find("a range needs from, to and steps"), std::string::npos);
  const KeyRow* method = Find(sweep, "random.method");
  ASSERT_NE(method, nullptr);
  EXPECT_EQ(method->type, "enum (uniform, normal, latin_hypercube)");
  EXPECT_EQ(method->value, "uniform");
  ASSERT_NE(Find(sweep, "random.axes[].low"), nullptr);
}

}  // namespace
}  // namespace zerog
