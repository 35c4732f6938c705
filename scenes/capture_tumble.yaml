# Capture of a drifting, tumbling target: drift 2 cm/s toward the arm and a 5 deg/s tumble about
# an axis that is not principal (so the spin axis itself wanders, as a free body's does). The
# arm tracks the handle's pose and rotation, matches both, closes in, grips, and detumbles the
# target within its force and torque budgets. Everything else is capture_static's.
extends: capture_static.yaml
name: capture_tumble
target:
  position_m: [-0.15, 0.0, 1.0]
  velocity_m_s: [0.02, 0.0, 0.0]
  angular_velocity_deg_s: [2.0, 2.5, 3.8]   # |w| = 5.0 deg/s, body frame, off every principal axis
script:
  - {t_s: 0.0, label: take-off, mode: position, position_m: [-0.15, 0.0, 1.0], position_move_s: 2.0}
  - {t_s: 6.0, label: release, mode: emulate}
