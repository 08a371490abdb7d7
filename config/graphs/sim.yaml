# The full stack on the physics simulator, lockstep, one host. The simulator starts
# last, once every control node reports ready, and ends the graph when its run is over.
# Runs in a private network namespace (occ_launch does that for graphs with a simulator).
name: sim
lcm_url: udpm://239.255.76.67:7667?ttl=0
record: true
nodes:
  - name: drivetrain
    command: occ_drivetrain --robot ${REPO}/config/robot.yaml --config ${REPO}/config/drivetrain.yaml --setpoint-channel OCC_WHEEL_FB
    host: robot
    restart: never
  - name: planar_control
    command: occ_planar_control --robot ${REPO}/config/robot.yaml --config ${REPO}/config/planar_control.yaml
    host: base
  - name: feedforward
    command: occ_feedforward --robot ${REPO}/config/robot.yaml --config ${REPO}/config/feedforward.yaml --input OCC_WHEEL_PLAN --output OCC_WHEEL_FF
    host: robot
  - name: feedback
    command: occ_feedback --robot ${REPO}/config/robot.yaml --config ${REPO}/config/feedback.yaml --input OCC_WHEEL_FF --output OCC_WHEEL_FB
    host: robot
  - name: teleop
    command: occ_teleop --source mission --mission ${REPO}/config/missions/reference_track.yaml
    host: base
  - name: sim
    command: occ_sim --track ${REPO}/sim/tracks/reference.yaml --robot ${REPO}/config/robot.yaml --mode lockstep
    host: robot
    simulator: true
    ends_graph: true
