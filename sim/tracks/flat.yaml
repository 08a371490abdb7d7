# A long flat plate, horizontal: the ground of the calibration mission
# (config/missions/calibration.yaml), which drives forward and back on it.
spec: flat
slope_deg: 0.0
start_s_m: -0.400
end_s_m: 1.500          # never reached by the calibration mission (it ends on its duration)
drive_speed_m_s: 0.010
