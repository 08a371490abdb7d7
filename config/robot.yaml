# The robot: four-wheel skid-steered magnetic-wheel crawler of the ETH thesis
# "Obstacle climbing control" (F. Berlinger, ETH Zurich, 2013). Values marked [thesis] come from it
# (Table 2.1, §2.2, §4.1); the motor constants are not in the thesis: they are chosen
# to fit its numbers (reasoning beside each) and are the unknowns that ./occ calibrate fits.
# SI units everywhere.

geometry:
  wheel_radius_m: 0.030     # [thesis] r = 30 mm
  wheel_distance_m: 0.050   # [thesis] a = 50 mm, front-rear wheel-centre (shaft) distance, < 2r
  length_m: 0.110           # [thesis] robot length
  w_front_m: 0.160          # [thesis] lateral distance front wheels - COM
  w_rear_m: 0.110           # [thesis] lateral distance rear wheels - COM
  l_front_m: 0.025          # [thesis] longitudinal distance front axle - COM
  l_rear_m: 0.025           # [thesis] longitudinal distance rear axle - COM

mass_kg: 7.5                # [thesis] ~7.5 kg
magnet_force_n: 400.0       # [thesis] magnet force per wheel
wheel_torque_rating_nm: 4.0 # [thesis] wheel torque <= 4 N m (traction <= 133 N)
friction_coefficient: 0.5   # steel on steel, dry: traction saturates at mu*N (0.5*400 N = 200 N > 133 N)
# [thesis] gives a rolling counter-force <= 0.1 (steel on steel) as an upper bound. The
# convex apex multiplies the torque rolling resistance needs (docs/DESIGN.md §6): at 0.05 the
# 4 N m rating stalls the robot there, yet the thesis' robot crossed it, so the real value
# must be well below the bound; 0.01 (hard steel wheels on plate) lets it cross.
rolling_resistance: 0.01
gear_ratio: 264.0           # [thesis] motor:wheel = 198 * 16/12
gear_efficiency: 0.65       # 3-stage planetary (~0.66) times one spur stage (~0.97)
# The same efficiency applies in both power directions: driving, the wheel gets eta * N * the
# motor torque; back-driven, the motor gets eta / N * the wheel torque. The blend between
# the two is smooth over this power, as P / (|P| + P_s) (1 mW, far below the ~0.1 W a wheel
# takes at 10 mm/s).
gear_efficiency_smoothing_w: 0.001
# Torsional compliance between gearhead output and wheel (shaft, couplings, backlash
# taken as linear): 40 N m/rad winds up 0.1 rad at the 4 N m rating, typical for a
# small planetary gearhead driving through a spur pair.
drivetrain_stiffness_nm_rad: 40.0
# Structural damping of that compliance (rubber-free steel parts: a damping ratio of a
# few per cent against the reflected rotor inertia 3.8e-7 * 264^2 = 0.026 kg m^2, whose
# mode is at sqrt(40/0.026) = 39 rad/s: 2 * 0.1 * 39 * 0.026 = 0.2 N m s/rad). Must be > 0:
# the simulator's massless wheel sits between this damper and the creep law.
drivetrain_damping_nm_s_rad: 0.2
motor_sign: [1, -1, -1, 1]  # FL, FR, RR, RL: right motors are mounted mirrored [thesis §2.2]

# A 22 mm graphite-brush DC motor class (12 V). Chosen so that with gear 264 and
# efficiency 0.65: no-load speed 12 V / k_e = 895 rad/s -> wheel rim 0.10 m/s, above the
# thesis' drive speeds; the 4 N m rating needs 4 / (0.0134 * 264 * 0.65) = 1.74 A, under
# the stall current 12 V / 4.1 ohm = 2.9 A.
motor:
  resistance_ohm: 4.1
  inductance_h: 230.0e-6
  torque_constant_nm_a: 0.0134
  back_emf_v_s_rad: 0.0134
  rotor_inertia_kg_m2: 3.8e-7
  viscous_friction_nm_s_rad: 1.0e-6
  coulomb_friction_nm: 0.4e-3
  # Coulomb friction regularised as tau_c * w / (|w| + w_s): 2 rad/s at the motor is
  # 0.0076 rad/s at the wheel, 0.2 mm/s at the rim, far below the drive speeds.
  coulomb_smoothing_rad_s: 2.0

# Per-motor relative one-sigma spread (production tolerance), used by the simulator.
spread:
  resistance: 0.05
  torque_constant: 0.03
  friction: 0.2
  gear_efficiency: 0.02

# The motor controllers' speed loop ([thesis] each motor has its own speed controller).
controller:
  rate_hz: 2000.0
  kp_v_s_rad: 0.05          # volts per rad/s of motor speed error
  ki_v_rad: 2.0             # volts per rad of integrated error
  supply_voltage_v: 12.0
  current_limit_a: 1.74     # = the 4 N m wheel torque rating (see motor above)
  # The drive's speed estimate: encoder position difference per controller period,
  # first-order filtered (a 2048-count encoder at 2 kHz quantises speed to 6.1 rad/s).
  speed_filter_s: 0.002

# Rigid body (not in the thesis): a 7.5 kg box 110 mm long, 80 mm high, 320 mm wide
# (w_front = 160 mm each side): pitch m*(0.11^2+0.08^2)/12, yaw m*(0.11^2+0.32^2)/12.
body:
  pitch_inertia_kg_m2: 0.0116
  yaw_inertia_kg_m2: 0.0716
  # [thesis §4.2.1] COM in the middle between the axles; its height is not given. Motors,
  # gears and magnets sit on the axles, so it is taken on the wheel-centre line.
  com_height_m: 0.0

# Wheel-steel contact (not in the thesis).
contact:
  # Creep law: traction = C * slip ratio, saturating at mu * N. Kalker's linear theory for
  # a 30 mm steel wheel, ~10 mm wide, pressed with 400 N gives C of order 5e5 N; taken
  # lower (2e5 N) for surface roughness and wear. [thesis Table D.1] measured slip <= 0.26 %.
  creep_coefficient_n: 2.0e5
  # The slip ratio uses sqrt(v^2 + v_min^2) so that it stays finite at standstill.
  creep_min_speed_m_s: 0.001
  # Sign regularisation of rolling resistance: mu_r * N * v / sqrt(v^2 + this^2).
  rolling_smoothing_m_s: 0.001
  # Lateral skid friction while turning (mu * N, regularised over this lateral speed):
  # a coarse skid-steer model for planar control's angular speed on a flat plate.
  lateral_smoothing_m_s: 0.005

encoder_counts_per_rev: 2048.0  # motor side, 512 lines x4 quadrature
current_noise_a: 0.005
