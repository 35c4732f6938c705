# The paper's Fig. 3(a): the drone clamped on a stand, open-loop throttle 0 -> 0.5 -> 1.0 on
# all four motors. thrust.steady_N lists the steady total thrust per level; thrust.rise_63_s the
# time each step takes to reach 63.2 % of its speed change (T_m of eq. 10).
name: thrust_stand
duration_s: 6.0
seed: 1
drone:
  fixed_base: true
  initial_position_m: [0.0, 0.0, 1.0]
script:
  - {t_s: 0.0, label: idle, mode: open_loop, throttle: [0.0, 0.0, 0.0, 0.0]}
  - {t_s: 2.0, label: half throttle, throttle: [0.5, 0.5, 0.5, 0.5]}
  - {t_s: 4.0, label: full throttle, throttle: [1.0, 1.0, 1.0, 1.0]}
