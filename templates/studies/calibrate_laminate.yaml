# The calibration of the laminate (docs/materials.md "Strength scale"):
# one dimensionless knob, a scale on all six maximum-stress strengths of
# Table 2 (`failure.scale` of `gr_ep`), searched so that the paper's Type 1
# wall, 16 mm, m' = 0.11 g/cm, H_d = 1.4 mm, is perforated at 4 km/s and not
# at 3 km/s (the paper's Figure 4), at the default preset.
#
# Two series, one per velocity: each finds the scale below which that shot
# perforates the wall. The calibrated scale lies between the two limits
# (P at 4 km/s needs a scale below the 4 km/s limit, NP at 3 km/s one above
# the 3 km/s limit); `gr_ep_calibrated` in templates/materials.yaml takes it.
# The tolerance, 0.01, is 5 % of a scale of 0.2. With Table 2's strengths
# (scale 1) the wall is NP at both velocities; at scale 0.1 it is P at both
# at the default preset, so the first bracket is [0.1, 0.4].
#
#   whipple run templates/studies/calibrate_laminate.yaml --db cal.db --jobs 2
study:
  name: calibrate-laminate
  description: Gr/Ep strength scale for P at 4 km/s and NP at 3 km/s, Type 1, 16 mm, default preset
  scenario: ../paper/wall.yaml
  resolution: default
  sp_counts_as_failure: false
  max_attempts: 2
  series:
    - name: laminate-scale
      wall_type: 1
      wall_thickness: 16 mm
      projectile_mass: 0.11 g/cm
      shield_thickness: 1.4 mm
      velocity: [3 km/s, 4 km/s]
      search:
        variable: materials.gr_ep.failure.scale
        failure: below
        bracket: [0.1, 0.4]
        tolerance: 0.01
        bounds: [0.01, 1]
