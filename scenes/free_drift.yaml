# Zero-g emulation without contact: the cage emulates a free body drifting at 0.05 m/s and
# tumbling at 5°/s about an axis that is not principal, with an asymmetric inertia, so it
# nutates. The drone takes off, holds the release pose, and the body is released at 6 s,
# 4 s after the take-off ends: the altitude loop has settled (its integral takes seconds).
name: free_drift
duration_s: 36.0
seed: 1
drone:
  servo2:
    continuous: true   # declared: the cage may roll all the way round
target:
  mass_kg: 0.9
  inertia_kg_m2: [4.0e-3, 6.0e-3, 8.0e-3]
  position_m: [0.0, 0.0, 1.0]
  attitude_deg: [0.0, 0.0, 0.0]
  velocity_m_s: [0.05, 0.0, 0.0]
  angular_velocity_deg_s: [4.0, 2.6, 1.5]   # |ω| = 5.0°/s, about no principal axis
metrics:
  from_s: 8.0          # cage figures count 2 s after release (the velocity step settles)
script:
  - {t_s: 0.0, label: take-off, mode: position, position_m: [0.0, 0.0, 1.0], position_move_s: 2.0}
  - {t_s: 6.0, label: release, mode: emulate}
