# Planar control (src/planar_control/README.md). Track widths w_front_m / w_rear_m come
# from config/robot.yaml. SI units.

# Commands beyond these are rejected and counted, not clipped.
max_linear_speed_m_s: 0.10
max_angular_speed_rad_s: 1.0
# A command whose fastest wheel (|v| + |omega| * w_front) would exceed this is scaled down
# as a whole, keeping its turning radius. Equal to the drivetrain's max_speed_m_s: 0.1 m/s
# is the simulated motors' no-load rim speed (robot.yaml); a 1 rad/s turn on the spot
# would need 0.16 m/s at the front wheels.
max_wheel_speed_m_s: 0.10

# Ramps of the commanded body speeds. 0.1 m/s^2 reaches the thesis' 20 mm/s in 0.2 s;
# a smooth start keeps the drivetrain from winding up (docs/DESIGN.md §6).
linear_accel_m_s2: 0.10
angular_accel_rad_s2: 1.0

# Ramps to zero when the deadman is released or the command goes stale.
stop_linear_decel_m_s2: 0.20
stop_angular_decel_rad_s2: 2.0

# A teleop command older than this (tick clock) is stale. 0 = off. The stop ramp ends by
# then: it starts when the command's age plus the ramp time from the current speeds (at the
# decelerations above: 0.1 s from 20 mm/s, 0.5 s from 100 mm/s) reaches the timeout
# (src/planar_control/README.md).
teleop_timeout_s: 0.5

# Lockstep with a mission on the tick clock (src/planar_control/README.md): a tick waits at
# most this long (wall clock) for the teleop's command stamped with it, which makes lockstep
# runs deterministic. 0 = never wait.
teleop_sync_wait_s: 0.05
