# Case B on the same wall after Case A (bench/guided/run.sh sets the method).
study:
  name: guided-case-b
  description: Case B on Type 1, 2 mm, coarse - mass limit at 4 km/s, 1.4 mm
  scenario: ../../templates/paper/wall.yaml
  resolution: coarse
  sp_counts_as_failure: false
  search_method: METHOD
  max_attempts: 2
  series:
    - name: case-b
      wall_type: 1
      wall_thickness: 2 mm
      velocity: 4 km/s
      shield_thickness: 1.4 mm
      search: {variable: projectile_mass, bracket: [0.04 g/cm, 0.11 g/cm], tolerance: 0.005 g/cm, bounds: [0.01 g/cm, 0.3 g/cm]}
