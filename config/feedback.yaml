# Feedback node (src/feedback/README.md). Gains are starting values; ./occ calibrate
# writes calibrated ones into a calibration file (--calibration FILE overrides these).
mode: default          # default | thesis
stale_timeout_ms: 20   # wheel state older than this → no correction, set-points pass through
thesis:                # App. C.2, in wheel units
  margin_nm: 0.3
  delta_vel_m_s_per_nm: 0.002
default:
  kp_per_nm: 0.15            # speed ratio per N m of side torque difference
  ki_per_nm_s: 3.0           # speed ratio per N m s
  margin_nm: 0.05            # deadband: torque noise floor
  max_ratio: 0.9             # the follower keeps at least 10 % of the planned speed
  max_ratio_rate_per_s: 20.0
  filter_hz: 20.0            # low-pass of the compensated torques (DESIGN.md §6)
