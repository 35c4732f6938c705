base: probe_impact.yaml
grid:
  - {key: probe.speed_m_s, range: {from: 0, to: 1, steps: 0.5}}
