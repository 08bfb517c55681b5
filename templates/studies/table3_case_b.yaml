# Table 3, Case B: Type 1, H_r = 16 mm, V = 4 km/s, H_d = 1.4 mm; the
# projectile mass per length is searched over the paper's 0.028-0.11 g/cm
# (the square projectile keeps its shape: side sqrt(m'/rho0)).
# On the calibrated laminate, `gr_ep_calibrated` (docs/materials.md "Strength
# scale"): with Table 2's own the 16 mm wall has no limit in Table 3's ranges.
study:
  name: table3-case-b
  description: Table 3 Case B, m' = 0.028-0.11 g/cm on Type 1, 16 mm, calibrated laminate
  scenario: ../paper/wall.yaml
  resolution: default
  sp_counts_as_failure: false
  max_attempts: 3
  series:
    - name: case-b
      wall_type: 1
      wall_thickness: 16 mm
      set: {wall.laminate: gr_ep_calibrated}
      velocity: 4.0 km/s
      shield_thickness: 1.4 mm
      search:
        variable: projectile_mass
        bracket: [0.028 g/cm, 0.11 g/cm]
        tolerance: 0.003 g/cm
        bounds: [0.01 g/cm, 0.3 g/cm]
