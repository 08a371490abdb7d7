# The on-board computer of the real robot: motor bridge on CAN, drivetrain, feedforward
# and feedback. Teleop and planar control run on the base station (base_station.yaml);
# both hosts share one LAN with ttl=1.
name: robot
lcm_url: udpm://239.255.76.67:7667?ttl=1
record: true
vars:
  # The drives' bus: can0 on the robot; local:NAME drives occ_can_emulator --interface
  # local:NAME instead (the graph tests, a bench without a CAN adapter).
  CAN_INTERFACE: can0
  # Keeps an engaged e-stop (./occ estop, the gamepad's, the keyboard's) across restarts of
  # the bridge and of the graph, until its holder releases it: beside the run folders
  # (out/runs/estop.latch; with the systemd units /var/lib/occ/robot/estop.latch), so the
  # next run finds it, from a checkout or an install.
  ESTOP_LATCH: ${RUN_DIR}/../estop.latch
nodes:
  - name: motor_bridge
    command: occ_motor_bridge --config ${REPO}/config/motor_bridge.yaml --robot ${REPO}/config/robot.yaml --interface ${CAN_INTERFACE} --estop-latch ${ESTOP_LATCH}
    host: robot
    restart: always
    required: true  # its failure stops the graph: the drives' heartbeat then stops them
    realtime_priority: 80  # its systemd unit runs it SCHED_FIFO (the CAN cycle)
    stop_timeout_s: 2
  - name: drivetrain
    command: occ_drivetrain --robot ${REPO}/config/robot.yaml --config ${REPO}/config/drivetrain.yaml --setpoint-channel OCC_WHEEL_FB
    host: robot
    restart: always
    required: true
  - name: feedforward
    command: occ_feedforward --robot ${REPO}/config/robot.yaml --config ${REPO}/config/feedforward.yaml --input OCC_WHEEL_PLAN --output OCC_WHEEL_FF
    host: robot
    restart: always
  - name: feedback
    command: occ_feedback --robot ${REPO}/config/robot.yaml --config ${REPO}/config/feedback.yaml --input OCC_WHEEL_FF --output OCC_WHEEL_FB
    host: robot
    restart: always
