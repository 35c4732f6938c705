#include "sim/cage_shadow.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "sim/ideal.hpp"
#include "sim/scene/scene.hpp"
#include "sim/trial.hpp"
#include "test_util.hpp"

namespace zerog {
namespace {

CageShadowSample At(double x) {
  return {Vec3(x, 0, 0), Quat::Identity(), Vec3::Zero(), Vec3::Zero()};
}

TEST(CageShadow, TheReaderSeesThePathTheWriterClosedAndNothingAfter) {
  CageShadow shadow(8);
  std::thread writer([&] {
    for (int k = 0; k < 5; ++k) shadow.Push(At(k));
    shadow.Close(true);
    shadow.Push(At(99));  // after the close: ignored
    shadow.Close(false);  // a second close changes nothing
  });
  const auto path = shadow.Wait();
  writer.join();
  ASSERT_EQ(path.size(), 5u);
  EXPECT_EQ(path.back().p_W.x(), 4.0);
}

TEST(CageShadow, AnUntouchedPathIsEmptyAndAFullOneStopsGrowing) {
  CageShadow untouched(4);
  untouched.Push(At(0));
  untouched.Close(false);
  EXPECT_TRUE(untouched.Wait().empty());
  CageShadow full(2);
  for (int k = 0; k < 5; ++k) full.Push(At(k));
  full.Close(true);
  EXPECT_EQ(full.Wait().size(), 2u);
}

// An emulated trial stepped to its first contact, its shadow path closed there.
struct ToFirstTouch {
  explicit ToFirstTouch(const SceneSpec& scene)
      : trial(scene), shadow(static_cast<std::size_t>(trial.total_steps()) + 1) {
    trial.ShadowInto(&shadow);
    while (trial.Step() && trial.contacts().episodes().empty()) {
    }
  }
  Trial trial;
  CageShadow shadow;
};

// The twin against the emulated trial it follows: until the touch the arm sees the same cage in
// both, so its joints are the same to the last bit at the touch, and the touch comes in the same
// step; after it the twin is free (its own contacts and motion).
TEST(CageShadow, TheTwinsArmMeetsTheCageInTheEmulatedArmsState) {
  const SceneSpec scene = LoadScene(test::ScenePath("capture_static.yaml"));
  ToFirstTouch emulated(scene);
  Trial& trial = emulated.trial;
  ASSERT_FALSE(trial.contacts().episodes().empty());
  const auto path = emulated.shadow.Wait();
  ASSERT_FALSE(path.empty());
  IdealTrial twin(scene);
  twin.Follow(path);
  while (twin.following() && twin.Step()) {
  }
  ASSERT_FALSE(twin.contacts().episodes().empty());
  EXPECT_EQ(twin.contacts().episodes().front().start_s,
            trial.contacts().episodes().front().start_s);
  ASSERT_NE(trial.arm(), nullptr);
  ASSERT_NE(twin.arm(), nullptr);
  EXPECT_EQ(twin.arm()->q(), trial.arm()->q());
  // The contact of that step meets the same points of the same pose. Its force is each body's
  // own: the damper is stepped implicitly with the mobility of the body it pushes (the vehicle's
  // cage, the free body).
  const auto& pe = trial.contacts().points();
  const auto& pt = twin.contacts().points();
  ASSERT_EQ(pe.size(), pt.size());
  for (std::size_t i = 0; i < pe.size(); ++i) EXPECT_EQ(pe[i].point_W, pt[i].point_W) << i;
}

// The sensitivity twin (fidelity.sensitivity) leaves the path's last state turning faster by the
// kick: one step after the touch it turns faster than the plain twin by the kick, but for what
// the touch's damper, which pushes against the rate, takes of it in that step (1.1 %; within 5 %);
// with no kick the two are the same to the last bit.
TEST(CageShadow, AKickedTwinLeavesTheTouchTurningFasterByTheKick) {
  const SceneSpec scene = LoadScene(test::ScenePath("capture_static.yaml"));
  ToFirstTouch emulated(scene);
  const auto path = emulated.shadow.Wait();
  ASSERT_FALSE(path.empty());
  const Vec3 kick_W = DegToRad(0.1) * Vec3(0.6, 0.0, 0.8);
  IdealTrial plain(scene), kicked(scene), unkicked(scene);
  plain.Follow(path);
  kicked.Follow(path, kick_W);
  unkicked.Follow(path, Vec3::Zero());
  for (IdealTrial* t : {&plain, &kicked, &unkicked}) {
    while (t->following() && t->Step()) {
    }
    ASSERT_TRUE(t->Step());
  }
  const FreeBodyState a = plain.state(), b = kicked.state(), c = unkicked.state();
  const Vec3 dw_W = b.q_WC * b.w_C - a.q_WC * a.w_C;
  EXPECT_NEAR((dw_W - kick_W).norm(), 0.0, 0.05 * kick_W.norm()) << dw_W.transpose();
  EXPECT_EQ(c.w_C, a.w_C);
  EXPECT_EQ(c.p_W, a.p_W);
}

}  // namespace
}  // namespace zerog
