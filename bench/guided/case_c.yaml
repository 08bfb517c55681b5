# Case C on the same wall after Cases A and B (bench/guided/run.sh sets the method).
study:
  name: guided-case-c
  description: Case C on Type 1, 2 mm, coarse - shield limit at 4 km/s, 0.11 g/cm
  scenario: ../../templates/paper/wall.yaml
  resolution: coarse
  sp_counts_as_failure: false
  search_method: METHOD
  max_attempts: 2
  series:
    - name: case-c
      wall_type: 1
      wall_thickness: 2 mm
      velocity: 4 km/s
      projectile_mass: 0.11 g/cm
      search: {variable: shield_thickness, bracket: [1.4 mm, 3.0 mm], tolerance: 0.1 mm, bounds: [0.5 mm, 6 mm]}
