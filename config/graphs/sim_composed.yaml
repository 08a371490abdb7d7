# config/graphs/sim.yaml with the control stages composed into one process (occ_composed:
# planar control, feedforward, feedback and the drivetrain manager on one LCM instance).
# Same channels, same messages, same motor commands tick by tick as the separate nodes
# (test/compose/composed_equals_separate_test.sh); teleop and the simulator stay apart.
# Lockstep, one host, in a private network namespace (occ_launch does that); the stages
# wait for their tick's teleop and set-point as in sim.yaml. E.g.
#   ./occ launch config/graphs/sim_composed.yaml --set DURATION_S=5
# Without feedforward: --set STAGES=planar_control,feedback,drivetrain --set FB_INPUT=OCC_WHEEL_PLAN
name: sim_composed
lcm_url: udpm://239.255.76.67:7667?ttl=0
record: true
vars:
  TRACK: sim/tracks/reference.yaml
  MISSION: config/missions/reference_track.yaml
  SEED: "1"
  RATE_HZ: "500"
  DURATION_S: "0"  # simulated seconds; 0 = until the rear wheel passes the track's end
  STAGES: planar_control,feedforward,feedback,drivetrain
  FF_MODE: exact
  FB_MODE: default
  FB_INPUT: OCC_WHEEL_FF
  DT_INPUT: OCC_WHEEL_FB
nodes:
  - name: composed
    command: occ_composed --stages ${STAGES} --robot ${REPO}/config/robot.yaml --planar-config ${REPO}/config/planar_control.yaml --planar-teleop-sync-from-start --planar-teleop-sync-wait-s 1.0 --ff-config ${REPO}/config/feedforward.yaml --ff-mode ${FF_MODE} --ff-input OCC_WHEEL_PLAN --ff-output OCC_WHEEL_FF --fb-config ${REPO}/config/feedback.yaml --fb-mode ${FB_MODE} --fb-input ${FB_INPUT} --fb-output OCC_WHEEL_FB --dt-config ${REPO}/config/drivetrain.yaml --dt-setpoint-channel ${DT_INPUT} --dt-setpoint-sync-wait-s 1.0
    host: robot
  - name: teleop
    command: occ_teleop --source mission --mission ${REPO}/${MISSION}
    host: base
  - name: sim
    command: occ_sim --track ${REPO}/${TRACK} --robot ${REPO}/config/robot.yaml --mode lockstep --rate-hz ${RATE_HZ} --seed ${SEED} --duration-s ${DURATION_S}
    host: robot
    simulator: true
    ends_graph: true
