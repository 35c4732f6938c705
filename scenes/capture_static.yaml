# Capture of a target at rest: the drone takes off, is released as a weightless body at rest
# (the virtual body has zero velocity), and the 7-DOF arm observes it, moves to the pre-grasp
# stand-off in front of the handle bar on the cage, matches, closes in at 2 cm/s, grips, holds
# and detumbles. The arm stands on a pedestal 1.25 m away along +x.
name: capture_static
duration_s: 22.0
seed: 1
drone:
  fixture:
    enabled: true
    position_m: [0.235, 0.0, 0.0]   # handle bar centre, cage frame: on the side facing the arm
target:
  mass_kg: 0.9
  inertia_kg_m2: [4.0e-3, 6.0e-3, 8.0e-3]
  position_m: [0.0, 0.0, 1.0]
contact:
  stiffness_N_m: 2.0e3    # rubber-padded fingers: a few mm of compression at the grip force
  damping_Ns_m: 20.0
  friction: 0.5
arm:
  enabled: true
  start_s: 6.5
  approach_speed_m_s: 0.02
  standoff_m: 0.06
metrics:
  from_s: 6.5
script:
  - {t_s: 0.0, label: take-off, mode: position, position_m: [0.0, 0.0, 1.0], position_move_s: 2.0}
  - {t_s: 6.0, label: release, mode: emulate}
