# The QEMU test's cascade stage (bridge_in_vm.sh, vm_cascade.cc): played by occ_teleop
# --clock wall into planar control -> drivetrain -> the real motor bridge on vcan0, once the
# drives are up. At 20 mm/s (the thesis' drive speed) every motor turns at
# 0.02 / 0.03 m * 264 = 176 rad/s, FL FR RR RL signs + - - + (config/robot.yaml
# motor_sign). Planar control ramps at 0.1 m/s^2: 0.2 s up, 0.4 s through the reversal,
# 0.2 s down, so each direction holds its speed for about 1.7 s. Lasts 5.5 s with the end
# hold.
name: vm_mission
description: 2 s forward at 20 mm/s, 2 s backward at 20 mm/s, stop
segments:
  - {duration_s: 0.5}
  - {linear_speed_m_s: 0.02, duration_s: 2.0}
  - {linear_speed_m_s: -0.02, duration_s: 2.0}
  - {duration_s: 0.7}
end_hold_s: 0.3
