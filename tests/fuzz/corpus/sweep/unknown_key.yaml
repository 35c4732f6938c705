base: probe_impact.yaml
grid:
  - {key: probe.speed_m_s, valus: [1]}
