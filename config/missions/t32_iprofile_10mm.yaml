# Thesis Table 3.2 No.6-10 on the 10 mm I-profile (thesis §3.1.3, six phases). The track
# starts the leading wheel 100 mm before the profile; announced at t = 2.5 s, 50 mm ahead.
name: t32_iprofile_10mm
description: Table 3.2 No.6-10, I-profile 10 mm, 20 mm/s, announced 50 mm ahead
segments:
  - {linear_speed_m_s: 0.02, distance_m: 0.30}
  - {duration_s: 2.0}
obstacles:
  - {at_s: 2.5, kind: iprofile, size_m: 0.010, distance_m: 0.05}
