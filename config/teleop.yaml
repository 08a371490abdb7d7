# Teleop (src/teleop/README.md): gamepad, keyboard and mission sources. SI units.

# Commands per second for the gamepad, the keyboard and --clock wall missions. Planar
# control ramps to zero once a command's age plus the stop ramp time from the current
# speeds reaches its teleop_timeout_s (0.5 s; src/planar_control/README.md). The ramp takes
# at most 0.25 s from any gamepad or keyboard command, so this must stay well above 4 Hz;
# a --clock wall mission at 90 mm/s (0.45 s ramp) needs well above 20 Hz. Tick-clock
# missions publish on every tick instead.
publish_rate_hz: 20.0

gamepad:
  # /dev/input/by-id/...-event-joystick (stable), /dev/input/eventN, or name:TEXT (the first
  # usable device whose name contains TEXT); overridden by --device. occ_teleop --list-devices
  # shows what it sees.
  device: /dev/input/event0
  # Axis and button names as evdev spells them (see `evtest`). Left stick of an Xbox or
  # Logitech F310 pad in XInput mode: ABS_Y is negative when pushed forward, ABS_X is
  # positive to the right, so both scales are negative (forward = +v, left = +omega).
  linear:
    axis: ABS_Y
    scale_m_s: -0.04          # full forward deflection = 40 mm/s (twice the thesis' drive speed)
    deadzone: 0.1
  angular:
    axis: ABS_X
    scale_rad_s: -0.5         # full left deflection = 0.5 rad/s (front wheels at 80 mm/s)
    deadzone: 0.1
  deadman_button: BTN_TL      # left shoulder button: hold to move
  # Operator actions on a press (src/teleop/operator_actions.h): concave_90, concave_135,
  # convex_270, iprofile, cancel (the last announcement), estop, estop_release (only this
  # gamepad's e-stop). A/B/Y/X, the right shoulder, Start and Back on an Xbox-style pad.
  buttons:
    BTN_SOUTH: concave_90
    BTN_EAST: concave_135
    BTN_NORTH: convex_270
    BTN_WEST: iprofile
    BTN_TR: cancel
    BTN_START: estop
    BTN_SELECT: estop_release
  reconnect_period_s: 1.0     # after an unplug, try to reopen the device this often

# What the gamepad's buttons and the keyboard's keys 1-4 announce: the leading wheel's
# distance to the edge the operator sees, and an I-profile's plate thickness.
announce:
  distance_m: 0.05
  iprofile_size_m: 0.01

keyboard:
  linear_step_m_s: 0.005
  angular_step_rad_s: 0.05
  max_linear_speed_m_s: 0.05
  max_angular_speed_rad_s: 0.5
