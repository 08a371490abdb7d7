# Thesis Table 3.2 No.6-10 on the 10 mm I-profile (thesis §3.1.3, six phases;
# sim/tracks/iprofile_10.yaml). The track starts the front wheel centre 150 mm before the
# profile; the operator announces it 100 mm ahead (at 5 s). Run occ_sim with
# --announce-obstacles false: these announcements replace the track's own.
name: t32_iprofile_10mm
description: Table 3.2 No.6-10, I-profile 10 mm, 10 mm/s, announced 100 mm ahead
segments:
  - {linear_speed_m_s: 0.010, distance_m: 0.46}
  - {duration_s: 2.0}
obstacles:
  - {at_s: 5.0, kind: iprofile, size_m: 0.010, distance_m: 0.10}
