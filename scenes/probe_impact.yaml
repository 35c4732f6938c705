# A kinematic probe (a padded 3 cm sphere) strikes the emulated cage through its centre of
# mass at 0.1 m/s, holds, and withdraws: a contact experiment without the arm. The target is
# at rest when released; the probe starts 0.29 m short of contact.
name: probe_impact
duration_s: 16.0
seed: 1
target:
  mass_kg: 0.9
  inertia_kg_m2: [4.0e-3, 6.0e-3, 8.0e-3]
  position_m: [0.0, 0.0, 1.0]
contact:
  stiffness_N_m: 1.0e3
  damping_Ns_m: 2.0
  friction: 0.3
  friction_model: regularized   # the model these strikes were characterised with (docs/contact.md)
probe:
  enabled: true
  radius_m: 0.03
  start_m: [0.5, 0.0, 1.0]
  direction: [-1.0, 0.0, 0.0]
  speed_m_s: 0.1
  start_s: 8.0
  travel_m: 0.33
  hold_s: 0.5
metrics:
  from_s: 8.0
script:
  - {t_s: 0.0, label: take-off, mode: position, position_m: [0.0, 0.0, 1.0], position_move_s: 2.0}
  - {t_s: 6.0, label: release, mode: emulate}
