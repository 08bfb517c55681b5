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
# around its 16 mm reference wall are our choice. Coarse probes of the
# calibrated laminate put the limits inside the 2-6 km/s bracket: Type 1
# 8 mm SP at 2 km/s and P at 3, 16 mm between 3 and 4 km/s, 24 mm SP at 4
# and P at 6 km/s; at 16 mm and 4 km/s, 2-A NP, 2-B SP, 3-A P, 3-B P
# (docs/paper.md "Figure 7").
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
