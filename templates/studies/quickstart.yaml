# The README's main job: a small real ballistic-limit study. One series on the
# paper's Type 1 Gr/Ep wall at the coarse preset: the impact velocity is
# bisected between 3 km/s (not perforated: detached spall, SP, which this
# study does not count as failure) and 4 km/s (perforated) to 0.25 km/s, the
# first two runs side by side with --jobs 2. The wall is 2 mm thick, one
# particle row per ply at this preset; each run ends when the wall's verdict
# is settled (docs/walls.md "End time"). Four runs.
study:
  name: quickstart
  description: Type 1, 2 mm, velocity limit between 3 and 4 km/s at the coarse preset
  scenario: ../paper/wall.yaml
  resolution: coarse
  sp_counts_as_failure: false
  max_attempts: 2
  # The impact the report's design answer is for (docs/reports.md "Design answer").
  threat: {velocity: 3 km/s, projectile_mass: 0.11 g/cm, shield_thickness: 1.4 mm}
  series:
    - name: type1-2mm-velocity
      wall_type: 1
      wall_thickness: 2 mm
      projectile_mass: 0.11 g/cm
      shield_thickness: 1.4 mm
      search:
        variable: velocity
        bracket: [3.0 km/s, 4.0 km/s]
        tolerance: 0.25 km/s
        bounds: [1.0 km/s, 7.0 km/s]
