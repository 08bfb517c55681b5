# Rear wall Type 3-A: Gr/Ep [0/90]s of 1/2 H_r on top, aluminium plate of 1/2 H_r behind it
# (docs/walls.md "Rear-wall types"; an assumption, the paper's Figure 3 is missing).
# The aluminium plate is bonded to the ply it touches; `--set wall.bond=contact`
# makes that interface a contact one for sensitivity studies. Format: type1.yaml.
layup:
  type: "3-A"
  description: Gr/Ep [0/90]s of 1/2 H_r on top, aluminium plate of 1/2 H_r behind it
  layers:
    - {name: ply1, material: laminate, fraction: 1/8, ply_angle: 0}
    - {name: ply2, material: laminate, fraction: 1/8, ply_angle: 90}
    - {name: ply3, material: laminate, fraction: 1/8, ply_angle: 90}
    - {name: ply4, material: laminate, fraction: 1/8, ply_angle: 0}
    - {name: plate, material: plate, fraction: 1/2}
  bonded:
    - [ply4, plate]
