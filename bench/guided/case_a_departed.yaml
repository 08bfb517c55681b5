# Case A again with remove_departed (docs/walls.md "Departed debris"): the
# same series, its debris that can no longer reach the wall taken out of the
# run; compared with case_a.yaml for runs, threshold, E_max,b and wall time.
study:
  name: guided-case-a-departed
  description: Case A on Type 1, 2 mm, coarse, remove_departed on - velocity limit at 0.11 g/cm, 1.4 mm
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
      set: {remove_departed: true}
      search: {variable: velocity, bracket: [3 km/s, 4 km/s], tolerance: 0.125 km/s, bounds: [1 km/s, 7 km/s]}
