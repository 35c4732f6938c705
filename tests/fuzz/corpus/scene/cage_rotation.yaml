# The paper's Fig. 3(b) and Fig. 8: while hovering, servo 1 and servo 2 each make a smooth 90°
# move in 1.0 s and back, first one at a time, then both together; then, in attitude mode,
# ±5° roll and pitch setpoint steps (altitude held). Sensors on.
name: cage_rotation
duration_s: 28.0
seed: 1
metrics:
  from_s: 5.0
script:
  - {t_s: 0.0, label: take-off, mode: position, position_m: [0.0, 0.0, 1.0], position_move_s: 2.0}
  - {t_s: 5.0, label: servo 1 to 90, servo1_deg: 90.0, servo_move_s: 1.0}
  - {t_s: 7.0, label: servo 1 back, servo1_deg: 0.0, servo_move_s: 1.0}
  - {t_s: 9.0, label: servo 2 to 90, servo2_deg: 90.0, servo_move_s: 1.0}
  - {t_s: 11.0, label: servo 2 back, servo2_deg: 0.0, servo_move_s: 1.0}
  - {t_s: 13.0, label: both to 90, servo1_deg: 90.0, servo2_deg: 90.0, servo_move_s: 1.0}
  - {t_s: 15.0, label: both back, servo1_deg: 0.0, servo2_deg: 0.0, servo_move_s: 1.0}
  # Attitude steps: +5, -5, +5, 0 in 0.5/1/0.5 s so that the drift they cause returns to rest.
  - {t_s: 17.0, label: roll +5, mode: attitude, roll_deg: 5.0, pitch_deg: 0.0}
  - {t_s: 17.5, label: roll -5, roll_deg: -5.0}
  - {t_s: 18.5, label: roll +5, roll_deg: 5.0}
  - {t_s: 19.0, label: roll 0, roll_deg: 0.0}
  - {t_s: 20.0, label: pitch +5, pitch_deg: 5.0}
  - {t_s: 20.5, label: pitch -5, pitch_deg: -5.0}
  - {t_s: 21.5, label: pitch +5, pitch_deg: 5.0}
  - {t_s: 22.0, label: pitch 0, pitch_deg: 0.0}
  - {t_s: 23.0, label: hover, mode: position, position_m: [0.0, 0.0, 1.0], position_move_s: 2.0}
