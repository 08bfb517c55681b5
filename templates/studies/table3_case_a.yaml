# Table 3, Case A: Type 1 Gr/Ep rear wall, H_r = 16 mm; the impact velocity is
# searched for the ballistic limit at m' = 0.11 g/cm and H_d = 1.4 mm. The
# paper: not perforated at 3 km/s, perforated at 4 km/s (Figure 4), so the
# first bracket is its 2.0-4.0 km/s range; widening may go to 1-8 km/s.
# On the calibrated laminate, `gr_ep_calibrated` (docs/materials.md "Strength
# scale"): with Table 2's own the 16 mm wall has no limit in Table 3's ranges.
study:
  name: table3-case-a
  description: Table 3 Case A, V = 2.0-4.0 km/s on Type 1, 16 mm, calibrated laminate
  scenario: ../paper/wall.yaml
  resolution: default
  sp_counts_as_failure: false
  max_attempts: 3
  series:
    - name: case-a
      wall_type: 1
      wall_thickness: 16 mm
      set: {wall.laminate: gr_ep_calibrated}
      projectile_mass: 0.11 g/cm
      shield_thickness: 1.4 mm
      search:
        variable: velocity
        bracket: [2.0 km/s, 4.0 km/s]
        tolerance: 0.05 km/s
        bounds: [1.0 km/s, 8.0 km/s]
