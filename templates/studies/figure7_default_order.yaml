# Do Figure 7's orderings at 16 mm hold at the default preset? The default
# check of the 16 mm points (`whipple converge` on figure7.yaml's store)
# found every hybrid P at both ends of its coarse bracket, so at default
# each hybrid's limit lies below its coarse safe value (2-A < 6.0625,
# 2-B < 3.72945, 3-A < 6.0, 3-B < 3.6 km/s), and Type 1's default limit is
# 3.266 ± 0.016 km/s (P at 3.28125; Table 3 Case A). One run per question
# then orders two walls at default:
#  - 2-A at 3.73 km/s and 3-A at 3.6 km/s, where 2-B and 3-B are P at
#    default: NP means the A type holds more than the B type (the paper:
#    B above A);
#  - 2-B and 3-B at 3.28125 km/s, where Type 1 is P at default: NP means
#    the hybrid holds more than Type 1 (the paper: hybrids above Type 1).
# P leaves that ordering open (both limits below the velocity). Where the
# first runs left it open (3-A P at 3.6, 2-B P at 3.28125 km/s), one run
# lower asks again: 3-A at 3.28125 km/s (against 3-B there) and 2-B at
# 3.25 km/s, where Type 1 is SP at default.
# docs/paper.md "Figure 7" has what they give.
study:
  name: figure7-default-order
  description: Figure 7's 16 mm orderings at default, one run per ordering, calibrated laminate
  scenario: ../paper/wall.yaml
  resolution: default
  sp_counts_as_failure: false
  max_attempts: 3
  series:
    - name: order-2a-2b
      wall_type: 2-A
      wall_thickness: 16 mm
      set: {wall.laminate: gr_ep_calibrated}
      projectile_mass: 0.11 g/cm
      shield_thickness: 1.4 mm
      sweep:
        variable: velocity
        values: [3.73 km/s]
    - name: order-3a-3b
      wall_type: 3-A
      wall_thickness: 16 mm
      set: {wall.laminate: gr_ep_calibrated}
      projectile_mass: 0.11 g/cm
      shield_thickness: 1.4 mm
      sweep:
        variable: velocity
        values: [3.6 km/s, 3.28125 km/s]
    - name: order-2b-type1
      wall_type: 2-B
      wall_thickness: 16 mm
      set: {wall.laminate: gr_ep_calibrated}
      projectile_mass: 0.11 g/cm
      shield_thickness: 1.4 mm
      sweep:
        variable: velocity
        values: [3.28125 km/s, 3.25 km/s]
    - name: order-3b-type1
      wall_type: 3-B
      wall_thickness: 16 mm
      set: {wall.laminate: gr_ep_calibrated}
      projectile_mass: 0.11 g/cm
      shield_thickness: 1.4 mm
      sweep:
        variable: velocity
        values: [3.28125 km/s]
