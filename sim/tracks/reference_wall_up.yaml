# The reference track (reference.yaml) on the rotated test ground: vertical wall, driving up.
# The thesis' test ground rotates (§2.2); gravity then loads the climb differently.
spec: triangle
slope_deg: 90            # vertical wall, driving up
# Front centre starts 150 mm before the first kink: 80 mm to settle, then the 50 mm
# baseline and the 20 mm margin of the first edge window (docs/DESIGN.md §8).
start_s_m: -0.150
end_s_m: 0.520          # rear centre 100 mm past the last kink (at s = 0.417 m)
drive_speed_m_s: 0.010  # the thesis' test speed class
obstacles:
  - {kind: concave, gamma_deg: 135, edge: 0, announce_distance_m: 0.10}
  - {kind: convex, gamma_deg: 270, edge: 1, announce_distance_m: 0.10}
  - {kind: concave, gamma_deg: 135, edge: 2, announce_distance_m: 0.10}
