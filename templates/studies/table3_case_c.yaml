# Table 3, Case C: Type 1, H_r = 16 mm, V = 4 km/s, m' = 0.11 g/cm; the debris
# shield thickness is searched. A thicker shield protects better, so failure
# lies below the threshold.
# On the calibrated laminate, `gr_ep_calibrated` (docs/materials.md "Strength
# scale"): with Table 2's own the 16 mm wall has no limit in Table 3's ranges.
# The paper searches 1.4-4.0 mm; at default this wall is perforated behind
# both (1.4 mm at 140 us, 4.0 mm at 339 us) and SP behind 6.6 mm, so the
# bracket is 4.0-6.6 mm (docs/paper.md, Figure 6), to 0.2 mm.
# Converged at default (6 runs, 4 h 15 min of one core): 6.194 +- 0.081 mm,
# E_max,b 0.0561 MJ/m^2; the P at 6.1125 mm came 0.2 us before its hard limit.
study:
  name: table3-case-c
  description: Table 3 Case C, H_d searched from 4.0-6.6 mm on Type 1, 16 mm, calibrated laminate
  scenario: ../paper/wall.yaml
  resolution: default
  sp_counts_as_failure: false
  max_attempts: 3
  series:
    - name: case-c
      wall_type: 1
      wall_thickness: 16 mm
      set: {wall.laminate: gr_ep_calibrated}
      velocity: 4.0 km/s
      projectile_mass: 0.11 g/cm
      search:
        variable: shield_thickness
        bracket: [4.0 mm, 6.6 mm]
        tolerance: 0.2 mm
        bounds: [0.5 mm, 8.0 mm]
