# The README's main job: a small real ballistic-limit study. One series on the
# paper's Type 1 Gr/Ep wall at the coarse preset: the impact velocity is
# bisected between 5 km/s (not perforated) and 6 km/s (perforated) to
# 0.25 km/s, the first two runs side by side with --jobs 2. The wall is 2 mm
# thick, one particle row per ply at this preset: at coarse a Type 1 wall of
# 4 mm or more is not perforated up to 6 km/s (docs/walls.md "Against the
# paper"), so a thinner wall is what gives a limit inside the paper's
# velocity range. Four runs, under a minute on two cores.
study:
  name: quickstart
  description: Type 1, 2 mm, velocity limit between 5 and 6 km/s at the coarse preset
  scenario: ../paper/wall.yaml
  resolution: coarse
  sp_counts_as_failure: false
  max_attempts: 2
  series:
    - name: type1-2mm-velocity
      wall_type: 1
      wall_thickness: 2 mm
      projectile_mass: 0.11 g/cm
      shield_thickness: 1.4 mm
      search:
        variable: velocity
        bracket: [5.0 km/s, 6.0 km/s]
        tolerance: 0.25 km/s
        bounds: [2.0 km/s, 7.0 km/s]
