script:
  - {t_s: 2, mode: hover}
  - {t_s: 1, label: late}
