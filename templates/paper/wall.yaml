# The paper's configuration (Figure 1, section 3.1): an aluminium projectile
# hits a debris shield; the debris cloud crosses the standoff and loads the
# rear wall. The run reports Ê (the debris kinetic energy per area on the
# wall's top face), Ê_max and the outcome P / SP / NP (docs/walls.md).
#
#   whipple simulate templates/paper/wall.yaml --out DIR \
#       --set velocity=3km/s --set wall.type=2-A --set resolution=coarse
#
# Every key below can be changed with --set KEY=VALUE (dotted path).
paper:
  name: paper-wall
  velocity: 4 km/s                 # impact velocity, along −y, impact angle 0°
  projectile:
    mass: 0.11 g/cm                # m′ per unit length; a square of side sqrt(m′/ρ0) = 2.0 mm
    material: aluminium
  shield:
    thickness: 1.4 mm              # H_d
    width: 30 mm                   # W_d
    material: aluminium
  standoff: 100 mm                 # shield rear face to the wall's top face
  wall:
    type: 1                        # templates/walls/type<TYPE>.yaml, or `none` (debris only)
    thickness: 16 mm               # H_r
    width: 400 mm                  # W_r
    bond: bonded                   # bonded | contact: the hybrid's plate-laminate interface
    laminate: gr_ep                # the plies' material: gr_ep (Table 2) or gr_ep_calibrated, or any of the materials file
    plate: aluminium               # the hybrids' plate
  resolution: default              # coarse | default | fine (docs/walls.md "Resolution")
  time:
    end: auto                      # auto: until the verdict is settled (docs/walls.md "End time"); or a fixed time
    limit: auto                    # hard limit of an auto end; auto: limit_factor × t_ref
    limit_factor: 6
    arrival_factor: 1.5            # t_ref = arrival_factor × (standoff + H_d) / V + wall_time × H_r
    wall_time: 1.5 us/mm           # per mm of wall thickness
    settle_fraction: 0.5           # zone kinetic energy below this × its peak ...
    failure_growth: 0.05           # ... the loose wall particles grow by at most this share ...
    quiet_time: 30 us              # ... and the damage gets no deeper, for this long
    settle_cracked_through: false  # a wall cut to its rear row never settles (true: it may)
    flux_fraction: 0.01            # debris still on its way below this × the energy crossed
    zone_half_width: 50 mm         # the impact zone whose kinetic energy is watched
    settle_check_every: 0.5 us
    stop_on_perforation: true      # false: a perforated run goes on to the hard limit
    perforation_hold: 2 us         # P must persist this long before the run stops
    courant: 0.3                   # ω of eq. (23)
    output_every: 6 us             # VTK frames
    step_history_every: 0.5 us     # samples of the time step and the particle that sets it
  sensor:
    bin_width: 1 mm                # Ê bins along the top face
    deposit: kernel                # kernel: each crossing spread by its own kernel; particle: one bin
    averaging_width: 40 mm         # Ê_max and Î_max: maxima of the profiles averaged over this width (docs/walls.md)
    history_bin: 0.25 us           # flux-history bins
    offset: auto                   # line height above the top face; auto: h_debris + h_wall
  outcome:                         # thresholds of the P / SP / NP classifier
    bond_factor: 2.0
    occupancy_factor: 1.0
    anchor_fraction: 0.5
    window_fraction: 0.9
    exit_distance: auto            # auto: one wall spacing
    ejecta_speed: 20 m/s
    ejecta_min_particles: 3
    check_every: 2 us
  sleep_wall: true                 # the wall is inactive until the debris comes near (exact)
  adaptivity:                      # particle generation and merger (section 2.5, steps 5-6; docs/adaptivity.md)
    enabled: true                  # `adaptivity: false` (or enabled: false) turns it off
    interval: 10                   # steps between checks
    generation: true
    merger: true
    generation_stretch: 2.0        # split an element edge longer than this × the lattice spacing (> sqrt 2)
    merge_distance: 0.3            # merge same-layer particles closer than this × the spacing (< stretch / 2)
    max_particles: 4000000         # generation stops here, with a warning
    h_over_dx: 0                   # of new particles; 0: each layer's own
    min_mass_fraction: 0.001       # no new particle (or donor) below this × the lattice mass rho0 dx^2
