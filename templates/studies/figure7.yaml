# Figure 7: E_max,b against the rear-wall thickness for the five wall types.
# Each series searches the impact velocity (m' = 0.11 g/cm, H_d = 1.4 mm) to
# the ballistic limit of one wall type and thickness; its E_max,b is the
# midpoint of the smallest perforating and the largest non-perforating
# E_max. With the calibrated laminate (`gr_ep_calibrated`: Table 2's
# strengths x 0.2125, docs/materials.md "Strength scale"): with Table 2's
# own laminate no Type 1 wall of 4 mm or more is perforated up to 6 km/s at
# coarse. Run at coarse (15 series; `whipple plan` prices them); the 16 mm
# points are then checked at default with `whipple converge --series ID`
# (docs/studies.md "Resolution checks").
#
# The paper does not print the thicknesses of Figure 7: 8, 16 and 24 mm
# around its 16 mm reference wall are our choice. At coarse the calibrated
# model's limits lie at 1.78-7.65 km/s (Type 1 1.78, 4.03, 4.82; 2-A 3.97,
# 6.09, 7.65; 2-B 1.97, 3.78, 4.75; 3-A 4.03, 6.03, 7.25; 3-B 1.84, 3.65,
# 4.62 km/s at 8, 16, 24 mm; docs/paper.md "Figure 7"): inside the 1-10 km/s
# bounds, with the 2-6 km/s bracket widened for the 8 mm Type 1 and the
# thick A walls. The full run took 98 runs, 7.9 h of CPU (mean 290 s per
# coarse run); `whipple plan --db STORE` prices runs from a store's own.
study:
  name: figure7
  description: Figure 7, E_max,b versus thickness for Types 1, 2-A, 2-B, 3-A, 3-B, calibrated laminate
  scenario: ../paper/wall.yaml
  resolution: coarse
  sp_counts_as_failure: false
  max_attempts: 3
  series:
    - name: fig7
      wall_type: [1, 2-A, 2-B, 3-A, 3-B]
      wall_thickness: [8 mm, 16 mm, 24 mm]
      set: {wall.laminate: gr_ep_calibrated}
      projectile_mass: 0.11 g/cm
      shield_thickness: 1.4 mm
      search:
        variable: velocity
        bracket: [2.0 km/s, 6.0 km/s]
        tolerance: 0.1 km/s
        bounds: [1.0 km/s, 10.0 km/s]
