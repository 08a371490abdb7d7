# Drivetrain manager (src/drivetrain/README.md). Gear ratio, motor signs, wheel radius and
# the nominal torque constant come from config/robot.yaml, per-motor constants from
# --calibration FILE. Limits act on the wheel-side rim-speed set-points. SI units.

# 0.1 m/s is the motors' no-load rim speed at 12 V (robot.yaml): beyond it the drives
# saturate anyway.
max_speed_m_s: 0.10
# 0.5 m/s^2 at the rim: the 20 mm/s drive speed in 40 ms, a fraction of what the 4 N m
# rating can accelerate (7.5 kg * 0.5 m/s^2 / 4 wheels * 0.03 m = 0.03 N m per wheel).
max_accel_m_s2: 0.5
# Reaches full acceleration in 10 ms: smooths the steps of the speed ratio at concave
# kinks over ~10 ms (docs/DESIGN.md §6) without lagging the feedforward.
max_jerk_m_s3: 50.0
# No set-point for 20 ms of tick time -> hold zero speed (10 ticks at 500 Hz).
setpoint_timeout_s: 0.020
