# Phone handset (Miller et al. 2003, Fig. 5): a box for the handle between two boxes for the ear
# piece (+x) and the mouth piece (-x), which reach down to the table. Made by us: 210 mm long,
# 50 mm wide and 48 mm tall at the ends, the handle 40 x 20 mm and 28 mm clear of the table.
# phone.ply is the true, rounded geometry; center_of_mass is that mesh's at uniform density.
units: m
frame: world
objects:
  - name: phone
    material: plastic
    mesh: mesh.ply
    center_of_mass: [0, 0, 0.02812]
    primitives:
      - name: handle
        type: box
        position: [0, 0, 0.038]
        orientation: [0, 0, 0, 1]
        size: [0.1, 0.04, 0.02]
      - name: ear_piece
        type: box
        position: [0.0775, 0, 0.024]
        orientation: [0, 0, 0, 1]
        size: [0.055, 0.05, 0.048]
      - name: mouth_piece
        type: box
        position: [-0.0775, 0, 0.024]
        orientation: [0, 0, 0, 1]
        size: [0.055, 0.05, 0.048]
obstacles: []
