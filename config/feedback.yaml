# Feedback node (src/feedback/README.md). Gains are starting values; ./occ calibrate
# writes calibrated ones into a calibration file (--calibration FILE overrides these).
mode: default          # default | thesis
stale_timeout_ms: 20   # wheel state older than this → no correction, set-points pass through
thesis:                # App. C.2, in wheel units
  margin_nm: 0.3
  delta_vel_m_s_per_nm: 0.002
default:
  # The loop (src/feedback/README.md): side torque difference e ≈ G · ∫ mismatch dt with
  # G ≈ 973 N m per m/s of mismatch (identified by ./occ calibrate from an obstacle run;
  # 40 N m/rad / 0.03 m = 1333 for the spring alone), so kp sets the crossover G · kp and
  # ki/kp the PI zero. A calibration file (--calibration) replaces kp, ki and margin.
  kp_m_s_per_nm: 0.02        # speed difference per N m of side torque difference
  ki_m_s_per_nm_s: 0.8       # speed difference per N m s
  margin_nm: 0.05            # deadband: torque noise floor
  max_slowdown: 1.15         # follower >= (1 - this) * lead: to rest (apex: q_m -> 0) and, to unwind
                             # a spring wound while it stood, backwards at <= 15 % of the lead speed
  max_rate_m_s2: 0.5         # rate limit of the correction (the drivetrain's acceleration limit)
  filter_hz: 20.0            # low-pass of the compensated torques (docs/DESIGN.md §6)
