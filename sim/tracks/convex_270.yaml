# One convex 270° edge: over the end of the plate and down its vertical face.
spec: "convex:270"
slope_deg: 0.0
start_s_m: -0.150
end_s_m: 0.150          # the arc is r*pi/2 = 47 mm long; rear centre ~100 mm past it
drive_speed_m_s: 0.010
obstacles:
  - {kind: convex, gamma_deg: 270, edge: 0, announce_distance_m: 0.10}
