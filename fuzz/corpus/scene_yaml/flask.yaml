# Erlenmeyer flask (Miller et al. 2003, Fig. 5): a cone for the body and a cylinder for the neck.
# Made by us after a 500 ml flask: 180 mm tall, 98 mm across the base, 34 mm neck. The cone's
# apex (z = 0.175) stays inside the neck, so the cone is a little steeper than the flask's side.
# flask.ply is the true geometry (2 mm glass, rounded base, beaded lip); center_of_mass is that
# mesh's at uniform density (an empty flask).
units: m
frame: world
objects:
  - name: flask
    material: glass
    mesh: mesh.ply
    center_of_mass: [0, 0, 0.05646]
    primitives:
      - name: body
        type: cone
        position: [0, 0, 0.0875]
        orientation: [0, 0, 0, 1]
        radius: 0.051
        height: 0.175
      - name: neck
        type: cylinder
        position: [0, 0, 0.1525]
        orientation: [0, 0, 0, 1]
        radius: 0.018
        height: 0.055
obstacles: []
