# A small, fast sweep for the batch tests: probe strikes at two speeds and two stiffnesses,
# the probe starting 4 cm short of the cage so that each 10 s trial has its contact.
name: sweep_small
base: ../../scenes/probe_impact.yaml
mode: emulated
seed: 3
repeats: 2
set: ["duration_s=10.0", "probe.start_s=7.0", "probe.start_m=[0.25, 0.0, 1.0]", "metrics.from_s=7.0"]
grid:
  - {key: probe.speed_m_s, values: [0.05, 0.1]}
  - {key: contact.stiffness_N_m, range: {from: 1.0e3, to: 1.0e4, steps: 2, log: true}}
