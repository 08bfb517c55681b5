# `whipple predict` measured (docs/studies.md "Predicting from debris-only
# runs"): two walls, Type 1 and Type 2-B at 2 mm, coarse preset. Each wall's
# limit comes from a velocity search (0.11 g/cm) and a mass search (4 km/s);
# the debris-only sweeps cover every value those searches can visit (their
# bracket on the 1/8 grid), so every bracketing impact has its debris-only
# load; twelve threats (none at a searched impact), run debris only and on
# both walls, score the predictions. About 50 wall runs (minutes each) and
# 29 debris-only runs (seconds each) at coarse.
#
#   build/whipple run bench/predict/predict_check.yaml --db /var/tmp/whipple/predict/p.db --jobs 2
#   build/whipple predict --db /var/tmp/whipple/predict/p.db
study:
  name: predict-check
  description: debris-only predictions against full runs, Type 1 and 2-B, 2 mm, coarse
  scenario: ../../templates/paper/wall.yaml
  resolution: coarse
  sp_counts_as_failure: false
  search_method: bisection
  max_attempts: 2
  series:
    - name: limit-velocity
      wall_type: [1, 2-B]
      wall_thickness: 2 mm
      projectile_mass: 0.11 g/cm
      shield_thickness: 1.4 mm
      search: {variable: velocity, bracket: [3 km/s, 4 km/s], tolerance: 0.125 km/s, bounds: [1 km/s, 7 km/s]}
    - name: limit-mass
      wall_type: [1, 2-B]
      wall_thickness: 2 mm
      velocity: 4 km/s
      shield_thickness: 1.4 mm
      search: {variable: projectile_mass, bracket: [0.055 g/cm, 0.11 g/cm], tolerance: 0.007 g/cm, bounds: [0.02 g/cm, 0.2 g/cm]}
    - name: debris-velocity-grid
      wall_type: none
      projectile_mass: 0.11 g/cm
      shield_thickness: 1.4 mm
      sweep:
        variable: velocity
        values: [3 km/s, 3.125 km/s, 3.25 km/s, 3.375 km/s, 3.5 km/s, 3.625 km/s, 3.75 km/s, 3.875 km/s, 4 km/s]
    - name: debris-mass-grid
      wall_type: none
      velocity: 4 km/s
      shield_thickness: 1.4 mm
      sweep:
        variable: projectile_mass
        values: [0.055 g/cm, 0.061875 g/cm, 0.06875 g/cm, 0.075625 g/cm, 0.0825 g/cm, 0.089375 g/cm, 0.09625 g/cm, 0.103125 g/cm]
    - name: threats
      wall_type: [none, 1, 2-B]
      wall_thickness: 2 mm
      projectile_mass: [0.07 g/cm, 0.15 g/cm]
      shield_thickness: 1.4 mm
      sweep: {variable: velocity, values: [2.5 km/s, 3 km/s, 4.5 km/s, 5.5 km/s, 6.5 km/s, 8 km/s]}
