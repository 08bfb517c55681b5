# The README's main job: a small real ballistic-limit study. One series on the
# paper's Type 1 Gr/Ep wall, H_r = 16 mm, at the coarse preset: the impact
# velocity is bisected from the bracket 3-4 km/s (the paper: not perforated
# at 3 km/s, perforated at 4 km/s) to 0.5 km/s, two runs side by side with
# --jobs 2. At this preset 4 km/s is not perforated, so the search widens
# within the bounds: 3, 4, 5 (P), 4.5 km/s (NP) — four runs, about 3 minutes
# on two cores (docs/walls.md "Against the paper").
study:
  name: quickstart
  description: Type 1, 16 mm, velocity limit between 3 and 4 km/s at the coarse preset
  scenario: ../paper/wall.yaml
  resolution: coarse
  sp_counts_as_failure: false
  max_attempts: 2
  series:
    - name: type1-16mm-velocity
      wall_type: 1
      wall_thickness: 16 mm
      projectile_mass: 0.11 g/cm
      shield_thickness: 1.4 mm
      search:
        variable: velocity
        bracket: [3.0 km/s, 4.0 km/s]
        tolerance: 0.5 km/s
        bounds: [2.0 km/s, 6.0 km/s]
