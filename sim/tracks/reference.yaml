# Thesis reference track (Appendix A.5, D.3, D.10): the 45°-45°-90° triangular obstacle
# with 210 mm legs on the main plate. Flat, up the 45° slope (concave 135°), over the apex
# (convex 270°), down the other slope (concave 135°), flat. Its wheel-centre path is
# 2*210 - 210*sqrt(2) - 4 r tan(22.5°) + r pi/2 = 120.4 mm longer than the horizontal
# distance (the thesis' Table D.1 writes 117 mm, rounding the 297 mm base to 300 mm).
spec: triangle
slope_deg: 0.0          # horizontal test ground
# Front centre starts 150 mm before the first kink: 80 mm to settle, then the 50 mm
# baseline and the 20 mm margin of the first edge window (docs/DESIGN.md §8).
start_s_m: -0.150
end_s_m: 0.520          # rear centre 100 mm past the last kink (at s = 0.417 m)
drive_speed_m_s: 0.010  # the thesis' test speed class
obstacles:
  - {kind: concave, gamma_deg: 135, edge: 0, announce_distance_m: 0.10}
  - {kind: convex, gamma_deg: 270, edge: 1, announce_distance_m: 0.10}
  - {kind: concave, gamma_deg: 135, edge: 2, announce_distance_m: 0.10}
