# Rotor 1 (front-right) fails entirely at t = 4 s in hover at 1 m. A quadrotor cannot hold its
# attitude on three rotors with this controller (no yaw-sacrificing fallback): it flips and falls.
# Expected status: "crashed: the cage hit the floor …".
extends: hover.yaml
name: fault_rotor_failure
duration_s: 6.0
script:
  - {t_s: 0.0, label: take-off, mode: position, position_m: [0.0, 0.0, 1.0], position_move_s: 2.0}
faults:
  - {type: rotor_failure, rotor: 1, t_s: 4.0}
