# Is a Figure 7 wall's verdict monotone in the impact velocity? A search
# (figure7.yaml) assumes it: it brackets one crossing from NP to P and
# reports it as the limit. These sweeps run the walls where that was in
# doubt at velocities the searches did not visit: 3-A at 16 mm below its
# search's first run (5.2 km/s, NP; a single shot at 4 km/s was P), 3-A at
# 24 mm likewise, and 2-B at 16 mm above its search's bracket (3.11 NP,
# 3.20 P). docs/paper.md "Figure 7" has what they give.
study:
  name: figure7-monotone
  description: Figure 7 walls swept in velocity where the search's one crossing was in doubt, calibrated laminate
  scenario: ../paper/wall.yaml
  resolution: coarse
  sp_counts_as_failure: false
  max_attempts: 3
  series:
    - name: sweep-3a16
      wall_type: 3-A
      wall_thickness: 16 mm
      set: {wall.laminate: gr_ep_calibrated}
      projectile_mass: 0.11 g/cm
      shield_thickness: 1.4 mm
      sweep:
        variable: velocity
        values: [3.0 km/s, 4.0 km/s, 4.6 km/s]
    - name: sweep-3a24
      wall_type: 3-A
      wall_thickness: 24 mm
      set: {wall.laminate: gr_ep_calibrated}
      projectile_mass: 0.11 g/cm
      shield_thickness: 1.4 mm
      sweep:
        variable: velocity
        values: [4.0 km/s, 5.0 km/s]
    - name: sweep-2b16
      wall_type: 2-B
      wall_thickness: 16 mm
      set: {wall.laminate: gr_ep_calibrated}
      projectile_mass: 0.11 g/cm
      shield_thickness: 1.4 mm
      sweep:
        variable: velocity
        values: [3.4 km/s, 3.7 km/s, 4.0 km/s, 5.0 km/s, 5.5 km/s, 6.0 km/s, 6.5 km/s, 7.0 km/s]
