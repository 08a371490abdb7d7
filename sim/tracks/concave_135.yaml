# One concave 135° edge: from the floor up a 45° plate.
spec: "concave:135"
slope_deg: 0.0
start_s_m: -0.150
end_s_m: 0.100
drive_speed_m_s: 0.010
obstacles:
  - {kind: concave, gamma_deg: 135, edge: 0, announce_distance_m: 0.10}
