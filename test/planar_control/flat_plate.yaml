# A flat horizontal plate for the planar cascade tests (the kinematics "flat" preset is
# 600 mm long, x = -300 .. 300 mm). The front wheel centre starts at s = -0.200 m, so
# 300 mm of straight travel ends 100 mm past the plate's middle; the runs end by
# --duration-s, before end_s_m.
spec: flat
slope_deg: 0.0
start_s_m: -0.200
end_s_m: 0.250
drive_speed_m_s: 0.020
