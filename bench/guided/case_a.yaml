# Real runs per limit, guided against bisection (docs/studies.md "Fewer runs
# per limit"), at coarse on the quickstart's wall (Type 1, 2 mm: Table 2's
# laminate has its limits there). Case A first, alone in the database: it
# has nothing to guide it, so both methods run the same five runs.
study:
  name: guided-case-a
  description: Case A on Type 1, 2 mm, coarse - velocity limit at 0.11 g/cm, 1.4 mm
  scenario: ../../templates/paper/wall.yaml
  resolution: coarse
  sp_counts_as_failure: false
  search_method: bisection
  max_attempts: 2
  series:
    - name: case-a
      wall_type: 1
      wall_thickness: 2 mm
      projectile_mass: 0.11 g/cm
      shield_thickness: 1.4 mm
      search: {variable: velocity, bracket: [3 km/s, 4 km/s], tolerance: 0.125 km/s, bounds: [1 km/s, 7 km/s]}
