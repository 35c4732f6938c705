// The comparison of --mode both (docs/verdicts.md): the emulated trial against the ideal free
// body, before contact against the free reference and from the first touch against the contact
// twin (sim/cage_shadow.hpp); the grasp's sensitivity from a second, kicked twin; and the
// comparison's part of the verdict, each figure against its tolerance (fidelity.* of the scene).
// sim/run.cpp runs the trials and writes the result.
#pragma once

#include <vector>

#include "sim/ideal.hpp"
#include "sim/scene/scene.hpp"
#include "sim/trial.hpp"
#include "sim/trial_summary.hpp"
#include "sim/verdict.hpp"

namespace zerog {

// The comparison's figures (fidelity.* of --mode both, but the sensitivity, the limits and the
// verdict): before contact, from `from_s` (after the release) to `to_s`, the first contact of
// either run, against the free reference `ideal`; the contacts' velocity changes, impulses and
// peaks, and the path from `touch_s` to the end, against `contact` (the contact twin, or `ideal`
// itself); the outcomes against `ideal`.
ComparisonFidelity Compare(const SceneSpec& scene, const Trial& trial, const IdealTrial& ideal,
                           const IdealTrial& contact, double from_s, double to_s, double touch_s);

// The contact's figures of a comparison against the free reference (fidelity.free_reference).
FreeReferenceContact FreeReferenceOf(const ComparisonFidelity& f);

// The sensitivity twin's difference at the touch: below what a measurement of the touch could
// tell (the emulated cage's rate wanders 0.21 °/s RMS off the free reference's before contact),
// 3-5 % of a shipped capture's touch spin-up (2-3 °/s) where the spin-up's tolerance is 30 %.
// Measured, seeds 1-10 (`zerog run scenes/SCENE.yaml --mode both --set seed=N`,
// fidelity.sensitivity): the ideal capture moves 0.01-0.10° RMS after contact on the shipped
// captures (capture_drift seed 1: 0.23°) and 0.01-0.07° on the 1.5 kg target, 0.02-0.49° on
// capture_tumble with pads of 1e3 N/m, where seven of the ten emulated runs miss the 0.5°.
inline constexpr double kSensitivityKick_deg_s = 0.1;

// The kick the sensitivity twin leaves the touch with (world frame, rad/s): the difference
// above, about the axis the emulated cage's first touch spun it up (`trial` was touched).
Vec3 SensitivityKick_W(const Trial& trial);

// fidelity.sensitivity: how far the kicked twin ends from the contact twin after `touch_s`, and
// whether that is half a post-contact tolerance or more.
GraspSensitivity Sensitivity(const IdealTrial& kicked, const IdealTrial& twin, double touch_s,
                             const FidelitySpec& tol);

// The comparison's part of the verdict: each figure of `f` against its tolerance, with the
// sentences that say where a miss arose. t_contact: the first contact of either run.
std::vector<FidelityReason> CompareVerdict(const ComparisonFidelity& f,
                                           const TrialSummary& emulated, const IdealSummary& ideal,
                                           const SceneSpec& scene, double t_contact, double t_end);

}  // namespace zerog
