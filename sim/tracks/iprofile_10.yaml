# The 10 mm I-profile: round the end of a 10 mm plate (two convex 270° corners 10 mm
# apart, one obstacle for the robot) and on along its underside, overhead.
spec: "iprofile:10"
slope_deg: 0.0
start_s_m: -0.150
end_s_m: 0.210          # two arcs of 47 mm + 10 mm, then the rear centre ~100 mm beyond
drive_speed_m_s: 0.010
obstacles:
  - {kind: iprofile, size_m: 0.010, edge: 0, announce_distance_m: 0.10}
