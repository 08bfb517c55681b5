# The README's main job: a small real ballistic-limit study. One series on the
# paper's Type 1 Gr/Ep wall at the coarse preset: the impact velocity is
# bisected between 3 km/s (not perforated) and 4 km/s (perforated) to
# 0.25 km/s, the first two runs side by side with --jobs 2. The wall is 4 mm
# thick: at this preset that wall shows the paper's Figure 4 pattern (NP at
# 3 km/s, P at 4 km/s), while the paper's 16 mm wall is not perforated up to
# 6 km/s here (docs/walls.md "Against the paper"). Four runs, under a
# minute on two cores.
study:
  name: quickstart
  description: Type 1, 4 mm, velocity limit between 3 and 4 km/s at the coarse preset
  scenario: ../paper/wall.yaml
  resolution: coarse
  sp_counts_as_failure: false
  max_attempts: 2
  series:
    - name: type1-4mm-velocity
      wall_type: 1
      wall_thickness: 4 mm
      projectile_mass: 0.11 g/cm
      shield_thickness: 1.4 mm
      search:
        variable: velocity
        bracket: [3.0 km/s, 4.0 km/s]
        tolerance: 0.25 km/s
        bounds: [2.0 km/s, 6.0 km/s]
