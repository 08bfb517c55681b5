# Rear wall Type 1: Gr/Ep [0/90]s cross-ply (docs/walls.md "Rear-wall types"; the
# paper's Figure 3 is missing, so this layup is an assumption).
#
# A layup is data: `whipple simulate templates/paper/wall.yaml --set wall.type=NAME`
# reads templates/walls/typeNAME.yaml (docs/walls.md "Adding a wall type").
#   layers:    from the top face (the one the debris reaches first) down;
#              `fraction` of the wall thickness H_r (the fractions sum to 1;
#              a plain number or a ratio such as `3/16`);
#              `material` a role, `laminate` (the plies) or `plate` (the
#              hybrids' metal), filled by the scenario's `wall.laminate` /
#              `wall.plate` (Gr/Ep and aluminium by default), or the name of a
#              material of templates/materials.yaml;
#              `ply_angle` 0 (fibres along x) or 90 (fibres along z) for plies.
#   bonded:    pairs of layers that form one continuum; every other pair of
#              layers meets through the contact rule (positive pressure only,
#              only while approaching, docs/assumptions.md "Contact and failed material").
layup:
  type: "1"
  description: Gr/Ep [0/90]s, plies of H_r/4
  layers:
    - {name: ply1, material: laminate, fraction: 1/4, ply_angle: 0}
    - {name: ply2, material: laminate, fraction: 1/4, ply_angle: 90}
    - {name: ply3, material: laminate, fraction: 1/4, ply_angle: 90}
    - {name: ply4, material: laminate, fraction: 1/4, ply_angle: 0}
