# The base station: gamepad teleop and planar control, talking to the robot host
# (robot.yaml) over one LAN with ttl=1.
name: base_station
lcm_url: udpm://239.255.76.67:7667?ttl=1
record: true
vars:
  TELEOP: gamepad  # or keyboard, or mission (plays MISSION on the robot's tick clock)
  MISSION: ${REPO}/config/missions/straight_0p2m.yaml
nodes:
  - name: planar_control
    command: occ_planar_control --robot ${REPO}/config/robot.yaml --config ${REPO}/config/planar_control.yaml
    host: base
    restart: always
  - name: teleop
    command: occ_teleop --source ${TELEOP} --mission ${MISSION} --config ${REPO}/config/teleop.yaml
    host: base
    restart: always
