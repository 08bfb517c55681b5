# Rear wall Type 2-B: aluminium plate of 1/4 H_r on top, Gr/Ep [0/90]s of 3/4 H_r behind it
# (docs/walls.md "Rear-wall types"; an assumption, the paper's Figure 3 is missing).
# The aluminium plate is bonded to the ply it touches; `--set wall.bond=contact`
# makes that interface a contact one for sensitivity studies. Format: type1.yaml.
layup:
  type: "2-B"
  description: aluminium plate of 1/4 H_r on top, Gr/Ep [0/90]s of 3/4 H_r behind it
  layers:
    - {name: plate, material: plate, fraction: 1/4}
    - {name: ply1, material: laminate, fraction: 3/16, ply_angle: 0}
    - {name: ply2, material: laminate, fraction: 3/16, ply_angle: 90}
    - {name: ply3, material: laminate, fraction: 3/16, ply_angle: 90}
    - {name: ply4, material: laminate, fraction: 3/16, ply_angle: 0}
  bonded:
    - [plate, ply1]
