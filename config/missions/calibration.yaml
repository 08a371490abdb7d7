# Calibration mission (./occ calibrate, calib/README.md), in the spirit of WPILib SysId, on
# flat ground (sim/tracks/flat.yaml, or a clear plate on the robot): quasi-static ramps,
# forward and backward, for back-EMF, resistance and friction; speed steps (at planar
# control's acceleration limit, 0.1 m/s^2) for the inertia. Net travel: forward 1.08 m at
# most, back to the start twice. Lasts 77 s; record at least that (DURATION_S=80).
name: calibration
description: quasi-static ramps and speed steps, forward and backward, on flat ground
segments:
  - {duration_s: 1.0}
  # quasi-static ramps: 7.5 mm/s^2 (the inertia term stays under 3 % of the friction)
  - {linear_speed_m_s: 0.0, linear_speed_end_m_s: 0.09, duration_s: 12.0}
  - {linear_speed_m_s: 0.09, linear_speed_end_m_s: 0.0, duration_s: 12.0}
  - {duration_s: 1.0}
  - {linear_speed_m_s: 0.0, linear_speed_end_m_s: -0.09, duration_s: 12.0}
  - {linear_speed_m_s: -0.09, linear_speed_end_m_s: 0.0, duration_s: 12.0}
  - {duration_s: 1.0}
  # steps up and down, forward then backward (0.1 m/s^2 ramps between the levels)
  - {linear_speed_m_s: 0.03, duration_s: 3.0}
  - {linear_speed_m_s: 0.06, duration_s: 3.0}
  - {linear_speed_m_s: 0.09, duration_s: 3.0}
  - {linear_speed_m_s: 0.03, duration_s: 3.0}
  - {duration_s: 1.0}
  - {linear_speed_m_s: -0.03, duration_s: 3.0}
  - {linear_speed_m_s: -0.06, duration_s: 3.0}
  - {linear_speed_m_s: -0.09, duration_s: 3.0}
  - {linear_speed_m_s: -0.03, duration_s: 3.0}
  - {duration_s: 1.0}
end_hold_s: 0.5
