# One concave 90° edge: from the floor up a vertical plate (thesis Fig. D.11).
spec: "concave:90"
slope_deg: 0.0
start_s_m: -0.150
end_s_m: 0.100          # rear centre 100 mm up the wall
drive_speed_m_s: 0.010
obstacles:
  - {kind: concave, gamma_deg: 90, edge: 0, announce_distance_m: 0.10}
