base: probe_impact.yaml
grid:
  - {key: probe.speed_m_s, values: [0.1]}
random: {count: 2, axes: [{key: contact.friction, low: 0.1, high: 0.9}]}
