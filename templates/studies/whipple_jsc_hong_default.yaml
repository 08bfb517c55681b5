# The JSC validation (docs/whipple.md "Against the JSC equation") at the
# default preset, with Hong et al. 2023's Johnson-Cook fracture constants
# for 6061 in place of Lesuer's (docs/materials.md "Aluminium 6061-T6"):
# D1 = 0.29, D2 = 1.356, D3 = -2.567, set for every body of the alloy.
# The equation gives d_c = 2.03, 3.50 and 4.96 mm at 3, 5 and 7 km/s; the
# brackets come from single default shots on this reading (docs/whipple.md),
# the searches widen where a bracket does not hold. SP counts as failure,
# as in the equation.
#
#   whipple plan templates/studies/whipple_jsc_hong_default.yaml --jobs 2
#   whipple run  templates/studies/whipple_jsc_hong_default.yaml --db jsc_hong.db --jobs 2 --threads-per-job 1
study:
  name: whipple-jsc-hong-default
  description: Critical sphere diameter at 3, 5 and 7 km/s, default preset, Hong et al. 2023 fracture constants
  scenario: ../whipple/shot.yaml
  resolution: default
  sp_counts_as_failure: true
  max_attempts: 2
  set: {materials.aluminium_6061_t6.damage.D1: 0.29, materials.aluminium_6061_t6.damage.D2: 1.356, materials.aluminium_6061_t6.damage.D3: -2.567}
  series:
    - name: jsc-3kms
      set: {projectile.velocity: 3 km/s}
      search: {variable: projectile.diameter, failure: above, bracket: [2.4 mm, 4.0 mm], tolerance: 0.1 mm, bounds: [1.0 mm, 8 mm]}
    - name: jsc-5kms
      set: {projectile.velocity: 5 km/s}
      search: {variable: projectile.diameter, failure: above, bracket: [3.0 mm, 4.0 mm], tolerance: 0.1 mm, bounds: [1.0 mm, 10 mm]}
    - name: jsc-7kms
      set: {projectile.velocity: 7 km/s}
      search: {variable: projectile.diameter, failure: above, bracket: [4.0 mm, 4.5 mm], tolerance: 0.1 mm, bounds: [1.0 mm, 12 mm]}
