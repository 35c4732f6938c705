base: probe_impact.yaml
seed: 9
random:
  count: 5
  method: latin_hypercube
  axes:
    - {key: probe.speed_m_s, low: 0.02, high: 0.22}
    - {key: probe.start_m, low: [0.5, -0.05, 0.95], high: [0.5, 0.05, 1.05]}
