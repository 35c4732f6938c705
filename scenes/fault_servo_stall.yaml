# Servo 1 stalls for 1 s in the middle of the paper's cage rotation (servo 1 to 90° over 1 s, here
# from t = 3 s): it holds the angle it had at t = 3.3 s, then resumes and catches up with the
# command. The servo feedforward keeps cancelling a cage motion that does not happen, and the
# catch-up comes without it: the vehicle is knocked off its setpoint by ~0.2 m. Expected:
# recovered once the position is back within 0.1 m and the joint within 2° of its reference.
extends: cage_rotation.yaml
name: fault_servo_stall
metrics:
  from_s: 3.0
duration_s: 8.0
script:
  - {t_s: 0.0, label: take-off, mode: position, position_m: [0.0, 0.0, 1.0], position_move_s: 2.0}
  - {t_s: 3.0, label: servo 1 to 90, servo1_deg: 90.0, servo_move_s: 1.0}
faults:
  - {type: servo_stall, servo: 1, t_s: 3.3, duration_s: 1.0}
