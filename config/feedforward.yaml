# Feedforward node (src/feedforward/README.md). SI units unless the key says otherwise.
mode: exact              # exact | thesis-time | thesis-travel (--mode overrides)
table_step_mm: 0.1       # configuration table step; At() is O(1), a build takes ~2 ms
stale_timeout_ms: 20     # wheel state older than the plan by more -> plan passes through
cam:
  # Follower correction: -gain * (follower rotation - predicted) * r, so a tracking or
  # timing error decays with time constant 1/gain = 0.2 s instead of accumulating.
  gain_per_s: 5.0
  max_fraction: 0.2      # |correction| <= 20 % of the planned speed
smoothing:
  # q_m steps at concave kinks (e.g. 1 -> 0.375 at a 90° edge): blend over ~10 ms, or the
  # step shows up as a current spike (docs/DESIGN.md §6). 0 disables.
  duration_ms: 10
  step_threshold: 0.02   # per-tick change of a normalised set-point that counts as a step
limits:
  max_plan_speed_m_s: 0.5  # plans beyond (or non-finite) are rejected: zero, disabled
  max_distance_m: 2.0      # announcements farther ahead are rejected
  abort_backoff_m: 0.2     # the robot backed off this far before the edge -> cancel
  max_table_rows: 50000    # an announced profile's table (5 m at 0.1 mm): longer ones are refused
  thesis_max_ratio: 3.0    # thesis modes only: eq. 3.2 -> infinity at concave 90°; cap
