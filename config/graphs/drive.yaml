# The operator's practice run (./occ drive): the full stack on the physics simulator in real
# time, driven from this terminal's keyboard or a gamepad, with the operator's announcements
# and e-stop (config/teleop.yaml). Runs in a private network namespace, as every graph with
# a simulator: teleop runs inside it, attached to the launcher's terminal (`terminal: true`;
# the namespace is a network one, the terminal and /dev/input stay reachable). Quitting
# teleop (q) ends the run; the recording goes to the run folder for ./occ report.
name: drive
lcm_url: udpm://239.255.76.67:7667?ttl=0
record: true
vars:
  TRACK: sim/tracks/reference.yaml
  INPUT: keyboard          # keyboard | gamepad
  GAMEPAD_DEVICE: ""       # "" = config/teleop.yaml's gamepad.device
  TRACK_ANNOUNCES: "false" # true: the track announces its edges too (no practice in announcing)
  FF_MODE: exact
  FB_MODE: default
nodes:
  - name: drivetrain
    command: occ_drivetrain --robot ${REPO}/config/robot.yaml --config ${REPO}/config/drivetrain.yaml --setpoint-channel OCC_WHEEL_FB
    host: robot
  - name: feedforward
    command: occ_feedforward --robot ${REPO}/config/robot.yaml --config ${REPO}/config/feedforward.yaml --mode ${FF_MODE} --input OCC_WHEEL_PLAN --output OCC_WHEEL_FF
    host: robot
  - name: feedback
    command: occ_feedback --robot ${REPO}/config/robot.yaml --config ${REPO}/config/feedback.yaml --mode ${FB_MODE} --input OCC_WHEEL_FF --output OCC_WHEEL_FB
    host: robot
  - name: planar_control
    command: occ_planar_control --robot ${REPO}/config/robot.yaml --config ${REPO}/config/planar_control.yaml
    host: base
  - name: teleop
    command: occ_teleop --source ${INPUT} --device ${GAMEPAD_DEVICE}
    host: base
    terminal: true
    ends_graph: true  # q quits
  - name: sim  # last, once the control nodes are ready (as in sim.yaml)
    command: occ_sim --track ${REPO}/${TRACK} --robot ${REPO}/config/robot.yaml --mode realtime --rate-hz 500 --duration-s 0 --announce-obstacles ${TRACK_ANNOUNCES}
    host: robot
    simulator: true
    ends_graph: true  # the rear wheel past the track's end
