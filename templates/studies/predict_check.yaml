# How well a wall's limit, found once, predicts other threats' verdicts from
# their debris-only runs alone (`whipple predict`, docs/studies.md
# "Predicting from debris-only runs"). Two walls of the calibrated laminate
# at 16 mm, Type 1 and Type 3-B, each with a velocity threshold search (3-A
# was the first choice: at coarse it holds at 2.0 and at 5.2 km/s, so it has
# no limit in the bracket; docs/studies.md "Predictions measured"); ten
# threats (V, m' and H_d varied about Case A's) run on both walls, so that
# every prediction is scored against a full run. Coarse.
#
# The searches bisect [2.0, 5.2] km/s to 0.1 km/s, so every velocity they
# run lies on the 0.1 km/s grid that `debris` sweeps without a wall: the
# debris-only runs of the bracketing impacts are there whatever the limits
# (a debris-only run at coarse costs seconds). The velocity threats are
# five of those grid points.
study:
  name: predict-check
  description: whipple predict scored on 10 threats and 2 walls (Type 1 and 3-B, 16 mm, calibrated), coarse
  scenario: ../paper/wall.yaml
  resolution: coarse
  sp_counts_as_failure: false
  search_method: bisection
  max_attempts: 3
  set: {wall.laminate: gr_ep_calibrated}
  series:
    - name: limit
      wall_type: [1, 3-B]
      wall_thickness: 16 mm
      projectile_mass: 0.11 g/cm
      shield_thickness: 1.4 mm
      search:
        variable: velocity
        bracket: [2.0 km/s, 5.2 km/s]
        tolerance: 0.1 km/s
    - name: debris
      wall_type: none
      projectile_mass: 0.11 g/cm
      shield_thickness: 1.4 mm
      sweep:
        variable: velocity
        values: [2.0 km/s, 2.1 km/s, 2.2 km/s, 2.3 km/s, 2.4 km/s, 2.5 km/s, 2.6 km/s, 2.7 km/s, 2.8 km/s, 2.9 km/s, 3.0 km/s, 3.1 km/s, 3.2 km/s, 3.3 km/s, 3.4 km/s, 3.5 km/s, 3.6 km/s, 3.7 km/s, 3.8 km/s, 3.9 km/s, 4.0 km/s, 4.1 km/s, 4.2 km/s, 4.3 km/s, 4.4 km/s, 4.5 km/s, 4.6 km/s, 4.7 km/s, 4.8 km/s, 4.9 km/s, 5.0 km/s, 5.1 km/s, 5.2 km/s]
    - name: threats-v
      wall_type: [1, 3-B]
      wall_thickness: 16 mm
      projectile_mass: 0.11 g/cm
      shield_thickness: 1.4 mm
      sweep:
        variable: velocity
        values: [2.5 km/s, 3.0 km/s, 3.5 km/s, 4.0 km/s, 4.5 km/s]
    - name: threats-m
      wall_type: [none, 1, 3-B]
      wall_thickness: 16 mm
      velocity: 3.5 km/s
      shield_thickness: 1.4 mm
      sweep:
        variable: projectile_mass
        values: [0.07 g/cm, 0.15 g/cm]
    - name: threats-hd
      wall_type: [none, 1, 3-B]
      wall_thickness: 16 mm
      velocity: 3.5 km/s
      projectile_mass: 0.11 g/cm
      sweep:
        variable: shield_thickness
        values: [1.0 mm, 2.0 mm, 2.8 mm]
