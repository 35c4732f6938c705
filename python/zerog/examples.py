"""A capture law written in Python: the example of docs/python.md, and what the tests and the
benchmark run (tests/python/, bench/python_bench.py).

    trial = zerog.Trial(scene, planner=zerog.examples.ApproachPlanner())

The trial calls tick(obs) at arm.control_rate_hz from arm.start_s on. obs holds what the rig
would see (the fixture estimate, delayed and noisy as the scene's sensing makes it; the tool
pose; the gripper; the wrist's contact wrench), and tick returns the command: the tool twist
V_WT = [v_W (m/s), w_W (rad/s)], whether the gripper closes, and the phase the law is in (the
trial's capture bookkeeping: entering "hold" from "grasp" is the capture).
"""

import numpy as np

from ._core import rotation_error


class ApproachPlanner:
    """Observe, approach the pre-grasp pose `standoff_m` out along the fixture's outward axis,
    close in at `speed_m_s`, grip, and hold compliantly: the shipped law's outline without its
    matching, stall and reach checks, or detumbling.

    Gains in 1/s; compliance in N s/m and N m s/rad (tool velocity = wrench / compliance)."""

    def __init__(self, observe_s=1.0, standoff_m=0.06, speed_m_s=0.02, gain_1_s=3.0,
                 tolerance_m=0.005, max_speed_m_s=0.2, compliance_Ns_m=60.0,
                 compliance_Nms_rad=3.0, grip_force_N=4.0):
        self.observe_s = observe_s
        self.standoff_m = standoff_m
        self.speed_m_s = speed_m_s
        self.gain_1_s = gain_1_s
        self.tolerance_m = tolerance_m
        self.max_speed_m_s = max_speed_m_s
        self.compliance_Ns_m = compliance_Ns_m
        self.compliance_Nms_rad = compliance_Nms_rad
        self.grip_force_N = grip_force_N
        self.phase = "observe"
        self.start_s = None
        self.s_m = standoff_m  # distance of the tracked pose from the grasp pose
        self.X_hold = None
        self.ticks = 0
        self.X_des = None  # the tracked pose, reported for the log (tool_err_m)

    def _track(self, obs, X_des, V_ff):
        """Twist toward X_des (4x4) with feedforward V_ff, speed-limited."""
        self.X_des = X_des
        X = obs["X_WT"]
        e_p = X_des[:3, 3] - X[:3, 3]
        e_r = rotation_error(X_des[:3, :3], X[:3, :3])
        V = np.asarray(V_ff, dtype=float).copy()
        V[:3] += self.gain_1_s * e_p
        V[3:] += self.gain_1_s * e_r
        v = np.linalg.norm(V[:3])
        if v > self.max_speed_m_s:
            V[:3] *= self.max_speed_m_s / v
        return V, float(np.linalg.norm(e_p))

    def _pose_at(self, obs, s_m):
        """The tool pose s_m out from the grasp pose along the fixture's outward axis x_F."""
        X = obs["X_W_grasp"].copy()
        X[:3, 3] += obs["fixture_R_WF"][:, 0] * s_m
        return X

    def tick(self, obs):
        self.ticks += 1
        t = obs["t_s"]
        if self.start_s is None:
            self.start_s = t
        if not obs["fixture_valid"]:
            return {"V_WT": np.zeros(6), "phase": self.phase}
        V_ff = obs["V_W_grasp"]
        if self.phase == "observe":
            if t - self.start_s >= self.observe_s:
                self.phase = "approach"
            return {"V_WT": np.zeros(6), "phase": self.phase}
        if self.phase == "approach":
            V, err = self._track(obs, self._pose_at(obs, self.standoff_m), V_ff)
            if err < self.tolerance_m:
                self.phase = "close_in"
            return {"V_WT": V, "phase": self.phase, "X_W_desired": self.X_des}
        if self.phase == "close_in":
            V_in = np.asarray(V_ff, dtype=float).copy()
            V_in[:3] -= obs["fixture_R_WF"][:, 0] * self.speed_m_s
            V, err = self._track(obs, self._pose_at(obs, self.s_m), V_in)
            if err < self.tolerance_m:
                self.s_m = max(0.0, self.s_m - self.speed_m_s * obs["dt_s"])
            if self.s_m <= 0.0 or obs["in_contact"]:
                self.phase = "grasp"
            return {"V_WT": V, "phase": self.phase, "X_W_desired": self.X_des}
        if self.phase == "grasp":
            V, _ = self._track(obs, self._pose_at(obs, self.s_m), V_ff)
            if obs["enclosed"] and obs["pad_force_N"] >= self.grip_force_N:
                self.phase = "hold"
                self.X_hold = obs["X_WT"].copy()
            elif obs["fully_closed"]:
                return {"phase": "aborted", "note": "missed: closed on nothing"}
            return {"V_WT": V, "close_gripper": True, "phase": self.phase,
                    "X_W_desired": self.X_des}
        # hold: compliant about the pose where it caught
        X = obs["X_WT"]
        V = np.zeros(6)
        V[:3] = (self.X_hold[:3, 3] - X[:3, 3]) + obs["force_on_tool_W_N"] / self.compliance_Ns_m
        V[3:] = rotation_error(self.X_hold[:3, :3], X[:3, :3]) + \
            obs["torque_on_tool_W_Nm"] / self.compliance_Nms_rad
        return {"V_WT": V, "close_gripper": True, "phase": "hold", "X_W_desired": self.X_hold}


class HoverController:
    """A flight law written in Python: the paper's cascade without its integrators and servo
    feedforward (position PD to a tilt and a thrust, attitude P to a body-rate demand, rate PD
    to a torque, the D term low-passed; without it the motor lag makes the yaw rate loop
    oscillate within 2 s). Passed as
    zerog.Trial(scene, controller=HoverController()), it is called at control.rates.rate_hz
    with the vehicle's measurements (estimates, not truth) and the script's references, and
    returns the collective thrust (N, along body z) and the body torques (N m); the project's
    mixer turns them into the four throttles.

    Gains as the shipped controller's defaults (robot/controller.hpp)."""

    def __init__(self, kp_xy_1_s2=1.5, kd_xy_1_s=2.2, kp_z_1_s2=3.0, kd_z_1_s=3.0,
                 kp_att_1_s=12.0, kp_rate_Nm_s_rad=(0.146, 0.2032, 0.2644), kd_over_kp_s=0.1,
                 derivative_cutoff_hz=15.0, max_tilt_deg=20.0):
        self.kp_xy, self.kd_xy = kp_xy_1_s2, kd_xy_1_s
        self.kp_z, self.kd_z = kp_z_1_s2, kd_z_1_s
        self.kp_att = kp_att_1_s
        self.kp_rate = np.asarray(kp_rate_Nm_s_rad)
        self.kd_over_kp = kd_over_kp_s
        self.cutoff_hz = derivative_cutoff_hz
        self.max_tilt = np.radians(max_tilt_deg)
        self.ticks = 0
        self.prev_e_w = None
        self.d_e_w = np.zeros(3)

    def tick(self, obs):
        self.ticks += 1
        g = obs["gravity_m_s2"]
        e_p = obs["ref_p_W_m"] - obs["p_W_m"]
        e_v = obs["ref_v_W_m_s"] - obs["v_W_m_s"]
        a = obs["ref_a_W_m_s2"] + np.array([self.kd_xy, self.kd_xy, self.kd_z]) * e_v + \
            np.array([self.kp_xy, self.kp_xy, self.kp_z]) * e_p
        thrust = max(0.0, obs["mass_kg"] * (g + a[2]))
        s, c = np.sin(obs["yaw_rad"]), np.cos(obs["yaw_rad"])
        roll = (s * a[0] - c * a[1]) / g
        pitch = (c * a[0] + s * a[1]) / g
        tilt = np.hypot(roll, pitch)
        if tilt > self.max_tilt:
            roll, pitch = roll * self.max_tilt / tilt, pitch * self.max_tilt / tilt
        e_yaw = (obs["ref_yaw_rad"] - obs["yaw_rad"] + np.pi) % (2 * np.pi) - np.pi
        e_att = np.array([roll - obs["roll_rad"], pitch - obs["pitch_rad"], e_yaw])
        e_w = self.kp_att * e_att - obs["rate_B_rad_s"]
        dt = obs["dt_s"]
        if self.prev_e_w is not None:
            k = 1.0 - np.exp(-2.0 * np.pi * self.cutoff_hz * dt)
            self.d_e_w += k * ((e_w - self.prev_e_w) / dt - self.d_e_w)
        self.prev_e_w = e_w
        torque = self.kp_rate * (e_w + self.kd_over_kp * self.d_e_w)
        return {"thrust_N": thrust, "torque_B_Nm": torque}
