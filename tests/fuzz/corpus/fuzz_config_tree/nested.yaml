ig:
  angular_step_deg: 2.5
  gain: oa
mission:
  max_scans: 12
  enabled: yes
list: [1, 2.5, -3e2]
words: [a, b]
empty:
