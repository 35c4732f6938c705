# A small capture sweep for the plot test: the tumbling capture, emulated only, at two approach
# speeds and two tumble rates, so that a map of capture.time_s has cells that differ.
name: sweep_capture_small
base: ../../scenes/capture_tumble.yaml
mode: emulated
seed: 5
set: ["duration_s=16.5"]
grid:
  - {key: arm.approach_speed_m_s, values: [0.02, 0.04]}
  - {key: target.angular_velocity_deg_s, values: [[0.0, 0.0, 0.0], [2.0, 2.5, 3.8]]}
