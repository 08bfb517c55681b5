# The README's main job: a small real ballistic-limit study. One series on the
# paper's Type 1 Gr/Ep wall at the coarse preset: the impact velocity is
# bisected between 2 km/s (not perforated) and 3 km/s (perforated) to
# 0.25 km/s, the first two runs side by side with --jobs 2. The wall is 2 mm
# thick, one particle row per ply at this preset; with the end of each run
# decided by the wall (docs/walls.md "End time") it is perforated from
# 3 km/s up, and not at 2 km/s. Four runs.
study:
  name: quickstart
  description: Type 1, 2 mm, velocity limit between 2 and 3 km/s at the coarse preset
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
        bracket: [2.0 km/s, 3.0 km/s]
        tolerance: 0.25 km/s
        bounds: [1.0 km/s, 7.0 km/s]
