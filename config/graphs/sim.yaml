# The full stack on the physics simulator, lockstep, one host. The simulator starts
# last, once every control node reports ready, and ends the graph when its run is over.
# Runs in a private network namespace (occ_launch does that for graphs with a simulator).
# Planar control waits for each tick's teleop command, and the drivetrain each motor tick for
# the set-point of the tick before, as long as the simulator waits for a command (1 s,
# occ_sim --lockstep-timeout-ms): a scheduling stall must not change the run, nor its replay
# (./occ replay), whose log player runs ahead of the nodes after a stall.
# Variables select the control mode (see tools/demo.sh), e.g.
#   ./occ launch config/graphs/sim.yaml --set FF_ENABLED=false --set DT_INPUT=OCC_WHEEL_PLAN
name: sim
lcm_url: udpm://239.255.76.67:7667?ttl=0
record: true
vars:
  TRACK: sim/tracks/reference.yaml
  MISSION: config/missions/reference_track.yaml
  SEED: "1"
  SIM_ROBOT: ${REPO}/config/robot.yaml  # the simulated robot (calibration runs give another)
  RATE_HZ: "500"
  DURATION_S: "0"  # simulated seconds; 0 = until the rear wheel passes the track's end
  FF_ENABLED: "true"
  FF_MODE: exact
  FB_ENABLED: "true"
  FB_MODE: default
  FB_INPUT: OCC_WHEEL_FF
  DT_INPUT: OCC_WHEEL_FB
nodes:
  - name: drivetrain
    command: occ_drivetrain --robot ${REPO}/config/robot.yaml --config ${REPO}/config/drivetrain.yaml --setpoint-channel ${DT_INPUT} --setpoint-sync-wait-s 1.0
    host: robot
  - name: planar_control
    command: occ_planar_control --robot ${REPO}/config/robot.yaml --config ${REPO}/config/planar_control.yaml --teleop-sync-from-start --teleop-sync-wait-s 1.0
    host: base
  - name: feedforward
    command: occ_feedforward --robot ${REPO}/config/robot.yaml --config ${REPO}/config/feedforward.yaml --mode ${FF_MODE} --input OCC_WHEEL_PLAN --output OCC_WHEEL_FF
    host: robot
    enabled: ${FF_ENABLED}
  - name: feedback
    command: occ_feedback --robot ${REPO}/config/robot.yaml --config ${REPO}/config/feedback.yaml --mode ${FB_MODE} --input ${FB_INPUT} --output OCC_WHEEL_FB
    host: robot
    enabled: ${FB_ENABLED}
  - name: teleop
    command: occ_teleop --source mission --mission ${REPO}/${MISSION}
    host: base
    ends_graph: true  # a mission that ends before the track (calibration) ends the run
  - name: sim
    command: occ_sim --track ${REPO}/${TRACK} --robot ${SIM_ROBOT} --mode lockstep --rate-hz ${RATE_HZ} --seed ${SEED} --duration-s ${DURATION_S}
    host: robot
    simulator: true
    ends_graph: true
