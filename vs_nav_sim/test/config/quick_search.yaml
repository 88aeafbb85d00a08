# fault_no_poster.test's overrides (navigate.launch config:=): the same bounded search,
# quicker — it starts after 4 s without a detection and turns 1 rad at a time at 0.8 rad/s,
# pausing 0.8 s — so that the test spends 15 s where the defaults take 40.
navigator:
  recognition_timeout: 4.0
  search: {speed: 0.8, step: 1.0, pause: 0.8}
