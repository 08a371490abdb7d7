# The reference track run of the demo graph (config/graphs/sim.yaml with
# sim/tracks/reference.yaml): straight at the track's 10 mm/s drive speed until the
# simulator ends the run (rear wheel centre past end_s_m = 0.520 m; the front starts at
# -0.150 m, so about 0.72 m of travel), then stop. Obstacles are announced by the track.
name: reference_track
description: reference track at 10 mm/s; the simulator ends the run, the track announces
segments:
  - {linear_speed_m_s: 0.010, distance_m: 0.85}
  - {duration_s: 2.0}
