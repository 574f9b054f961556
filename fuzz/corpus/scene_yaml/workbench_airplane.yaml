# Workbench world for the paper's Table II: a model airplane (data/models/airplane.yaml, the same entry) on a
# workbench among two other obstacles, within reach of a Puma 560 carrying the Barrett hand.
# Frame W: z up, the bench top is the plane z = 0, the object stands centred on the origin (as in
# its model file). The bench is 0.45 m high, so the floor is z = -0.45.
#
# arm (docs/arm.md): the Puma stands on the floor at x = -0.62 m facing +x (its pedestal clears
# the bench edge at x = -0.5 by 3 cm); its base frame B is at the shoulder, 0.67 m above the
# floor, i.e. 0.22 m above the bench top, 0.62 m from the object. The tool X_FH puts the Barrett
# palm frame H 0.139 m out along z_F: the 56 mm from the wrist centre (F in the DH model) to the
# flange face, and the 83 mm palm body behind the palm face (docs/hand.md); +z_H = +z_F.
units: m
frame: world
arm:
  model: puma560
  base: {position: [-0.62, 0, 0.22], orientation: [0, 0, 0, 1]}
  tool: {position: [0, 0, 0.139], orientation: [0, 0, 0, 1]}
objects:
  - name: airplane
    material: plastic
    mesh: mesh.ply
    center_of_mass: [0.0223, 0, 0.02534]
    primitives:
      - name: fuselage
        type: box
        position: [0, 0, 0.025]
        orientation: [0, 0, 0, 1]
        size: [0.4, 0.05, 0.05]
      - name: wings
        type: box
        position: [0.02, 0, 0.025]
        orientation: [0, 0, 0, 1]
        size: [0.08, 0.36, 0.01]
      - name: tail_plane
        type: box
        position: [-0.162, 0, 0.025]
        orientation: [0, 0, 0, 1]
        size: [0.04, 0.14, 0.006]
obstacles:
  - name: workbench
    material: wood
    primitives:
      - {name: top, type: box, position: [0, 0, -0.225], orientation: [0, 0, 0, 1],
         size: [1.0, 1.0, 0.45]}
  - name: toolbox
    material: wood
    primitives:
      - {name: body, type: box, position: [0.05, 0.38, 0.1], orientation: [0, 0, 0, 1],
         size: [0.3, 0.16, 0.2]}
  - name: crate
    material: wood
    primitives:
      - {name: body, type: box, position: [0.1, -0.4, 0.09], orientation: [0, 0, 0, 1],
         size: [0.18, 0.18, 0.18]}
