# Motor bridge: LCM <-> CANopen CiA 402 (cyclic synchronous velocity) for the four
# wheel drives (docs/DESIGN.md §5). Loaded by occ_motor_bridge and occ_can_emulator.
interface: can0
virtual_bus: false        # true for vcan: skips bitrate, restart-ms and state calls
bitrate_bit_s: 1000000
restart_ms: 0             # 0: the bridge recovers bus-off itself (can_do_restart)
rate_hz: 500.0            # SYNC/RPDO/TPDO cycle; 1 kHz exceeds the bus (see README)
node_ids: [1, 2, 3, 4]    # FL, FR, RR, RL
bridge_node_id: 127       # the bridge's own heartbeat id
watchdog_ms: 20.0         # no fresh OCC_MOTOR_CMD for this long -> target 0
watchdog_action: zero_velocity   # or quick_stop (drives ramp on 0x6085 and hold)
heartbeat:
  bridge_period_ms: 10.0    # bridge producer
  drive_consumer_ms: 30.0   # drives fault and ramp to 0 when the bridge is silent this long:
                            # 3 missed heartbeats; leaves the physics robot ~25 ms of the
                            # 100 ms stop budget to brake
  drive_period_ms: 20.0     # drives' producer (0x1017)
  bridge_timeout_ms: 60.0   # bridge reports a drive lost after this
sdo_timeout_ms: 50.0
boot_retry_ms: 500.0
quick_stop_decel_rad_s2: 20000.0  # 0x6085: 900 rad/s (no-load speed) to 0 in 45 ms
max_bus_load_percent: 80.0        # worst-case stuffing; refuse to start above
max_command_future_ms: 100.0      # reject OCC_MOTOR_CMD whose utime/seq lie further ahead of the tick
# The maximum motor speed (target clamp and the drives' 0x6080) is the robot file's no-load
# speed, supply voltage / back-EMF constant: --robot config/robot.yaml.
fault_resets_per_minute: 3        # then the drive stays faulted until it reboots or the bridge restarts
# What an EMCY error code (CiA 301) does to its drive: the first matching rule wins, x matches
# any hex digit, and a code no rule matches quick-stops the drive until its error reset (0x0000).
# 0x8140 (recovered from bus-off) is information, never an error.
emcy_policy:
  - {code: "0x8110", action: report}      # CAN overrun: frames lost, the watchdog covers it
  - {code: "0x8120", action: report}      # CAN error passive
  - {code: "0x4xxx", action: quick_stop}  # temperature
  - {code: "0x2xxx", action: quick_stop}  # current
  - {code: "0x3xxx", action: quick_stop}  # voltage
status_rate_hz: 10.0              # OCC_CAN_STATUS
units:
  velocity_rad_s_per_count: 0.001 # 0x606C/0x60FF: 1 mrad/s
  position_counts_per_rev: 2048.0 # 0x6064: 512-line encoder x4 (config/robot.yaml)
  voltage_v_per_count: 0.001      # 0x2010: mV
