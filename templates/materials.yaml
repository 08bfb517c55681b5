# Material library. Every value carries its unit; the input layer converts to
# SI once (docs/input.md lists the units accepted and every key).
#
# A material is: an equation of state (Mie-Grüneisen, eqs. (20)-(22)), a
# specific heat (T = T_room + e / C_p), and optionally a strength model with
# its failure model. A material without `strength:`, or with
# `hydrodynamic: true`, is a fluid: pressure only, no deviatoric stress.

materials:

  # Aluminium, the paper's Table 1: projectile, debris shield, hybrid-wall plate.
  aluminium:
    description: Aluminium alloy, Table 1 of the paper
    specific_heat: &aluminium_cp 0.87 J/(g K)
    room_temperature: &room 300 K          # T_room of eq. (14)
    eos: &aluminium_eos                    # eqs. (20)-(22)
      type: mie_gruneisen
      rho0: 2.785 g/cm^3
      c0: 5.33 km/s
      xi: 1.338                            # U_s = c0 + xi u_p
      gamma: 2.0                           # Grüneisen constant
    strength:                              # Johnson-Cook, eqs. (13)-(14)
      model: johnson_cook
      shear_modulus: 27.6 GPa
      yield0: 265 MPa
      B: 426 MPa
      C: 0.015
      n: 0.34
      m: 1.00
      melt_temperature: 775 K
      reference_rate: 1 1/s                # ε̇0 of eq. (13)
    damage:                                # Johnson-Cook fracture, eqs. (15)-(16)
      model: johnson_cook
      D1: 0.13
      D2: 0.13
      D3: -1.5
      D4: 0.011
      D5: 0.0

  # Aluminium 6061-T6, the bumper and wall alloy of the Whipple shields of
  # docs/whipple.md. EOS: Steinberg, UCRL-MA-106439 (1996); Johnson-Cook
  # strength and fracture: Lesuer, Kay & LeBlanc, UCRL-JC-134118 (2001).
  aluminium_6061_t6:
    description: Aluminium 6061-T6 (Steinberg EOS, Johnson-Cook of Lesuer et al.)
    specific_heat: 0.896 J/(g K)
    room_temperature: *room
    eos:
      type: mie_gruneisen
      rho0: 2.703 g/cm^3
      c0: 5.24 km/s
      xi: 1.40
      gamma: 1.97
    strength:
      model: johnson_cook
      shear_modulus: 27.6 GPa
      yield0: 324 MPa
      B: 114 MPa
      C: 0.002
      n: 0.42
      m: 1.34
      melt_temperature: 925 K
      reference_rate: 1 1/s
    damage:
      model: johnson_cook
      D1: -0.77
      D2: 1.45
      D3: -0.47
      D4: 0.0
      D5: 1.60

  # The same aluminium without strength: a Mie-Grüneisen fluid. Used by the
  # verification cases with analytic (hydrodynamic) answers.
  aluminium_hydrodynamic:
    description: Aluminium EOS of Table 1 without strength
    specific_heat: *aluminium_cp
    room_temperature: *room
    eos: *aluminium_eos
    hydrodynamic: true

  # Gr/Ep lamina, the paper's Table 2. Axis 1 = fibre; transversely isotropic.
  gr_ep:
    description: Gr/Ep (carbon/epoxy) lamina, Table 2 of the paper
    specific_heat: 1.00 J/(g K)
    room_temperature: *room
    eos: &gr_ep_eos
      type: mie_gruneisen
      rho0: 1.60 g/cm^3
      c0: 4.69 km/s
      xi: 1.57
      gamma: 0.87
    strength: &gr_ep_strength              # one-parameter visco-plasticity, eqs. (12), (17)-(19)
      model: orthotropic
      E11: 139 GPa
      E22: 9.85 GPa
      G12: 5.25 GPa
      G23: 3.8 GPa
      nu12: 0.25
      nu23: 0.38
      a66: 1.4                             # anisotropy of plastic flow, eq. (17)
      # How the stored stress and the EOS share the mean stress: linear_bulk
      # keeps Table 2's stiffness at small strain; deviatoric lets the EOS carry
      # all of it (docs/materials.md "Where the stress lives").
      eos_split: linear_bulk
      # Master curve of the total stress model (the paper does not print it):
      #   ε̄p = A (max(ε̄̇, reference_rate) / reference_rate)^(-rate_exponent) σ̄^n,
      #   σ̄ in `stress_unit`, ε̄̇ the ply's effective strain rate.
      # Maps to CompositeParams master_A (converted to 1/Pa^n), master_N,
      # master_rate_M, master_reference_rate. Calibrated, not measured: Table 2
      # S12 reached at ε̄̇ = 1e4 1/s with plastic shear strain = elastic, 10 %
      # plastic strain at Yt, flow stress +7 % per decade (docs/materials.md).
      master_curve:
        A: 8.96e-26                        # per Pa^n at the reference rate
        n: 2.7
        rate_exponent: 0.08
        reference_rate: 0.001 1/s
        stress_unit: Pa
    failure:                               # maximum stress, Table 2
      model: max_stress
      Xt: 1.45 GPa                         # tensile, fibre direction
      Xc: 1.45 GPa                         # compressive, fibre direction
      Yt: 0.260 GPa                        # tensile, transverse
      Yc: 1.03 GPa                         # compressive, transverse
      S12: 0.465 GPa                       # in-plane shear
      S23: 0.465 GPa                       # shear in the 2-3 plane
      compressive_failure: true            # Xc, Yc fail the ply too (docs/materials.md)

  # Gr/Ep lamina calibrated to the paper's Figure 4 verdicts: Table 2 with
  # its six maximum-stress strengths scaled by 0.2125, every other property
  # Table 2's (the same EOS and strength blocks). Found by
  # templates/studies/calibrate_laminate.yaml at the default preset (Type 1,
  # 16 mm, 0.11 g/cm, 1.4 mm shield; docs/materials.md "Strength scale"):
  # the 3 km/s shot is perforated below a scale in (0.203125, 0.2125], the
  # 4 km/s shot below one in (0.23125, 0.240625]; at 0.2125 both verdicts were
  # run: 3 km/s SP (not perforated), 4 km/s P. Labelled as calibrated
  # wherever it appears; Table 2's `gr_ep` stays the default laminate.
  gr_ep_calibrated:
    description: Gr/Ep lamina calibrated to the paper's Figure 4, Table 2 with its strengths scaled by 0.2125
    specific_heat: 1.00 J/(g K)
    room_temperature: *room
    eos: *gr_ep_eos
    strength: *gr_ep_strength
    failure:                               # maximum stress, Table 2's values, all six scaled
      model: max_stress
      Xt: 1.45 GPa
      Xc: 1.45 GPa
      Yt: 0.260 GPa
      Yc: 1.03 GPa
      S12: 0.465 GPa
      S23: 0.465 GPa
      compressive_failure: true
      scale: 0.2125                        # calibrated (above)
