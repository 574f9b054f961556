# Workbench world for the paper's Table II: a coffee mug (data/models/mug.yaml, the same entry) on a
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
  - name: mug
    material: glass
    mesh: mesh.ply
    center_of_mass: [0.00492, 0, 0.03962]
    primitives:
      - name: body
        type: cylinder
        position: [0, 0, 0.05]
        orientation: [0, 0, 0, 1]
        radius: 0.04
        height: 0.1
      - name: handle
        type: box
        position: [0.05875, 0, 0.056]
        orientation: [0, 0, 0, 1]
        size: [0.0375, 0.016, 0.06]
obstacles:
  - name: workbench
    material: wood
    primitives:
      - {name: top, type: box, position: [0, 0, -0.225], orientation: [0, 0, 0, 1],
         size: [1.0, 1.0, 0.45]}
  - name: toolbox
    material: wood
    primitives:
      - {name: body, type: box, position: [0.1, 0.32, 0.1], orientation: [0, 0, 0, 1],
         size: [0.3, 0.16, 0.2]}
  - name: crate
    material: wood
    primitives:
      - {name: body, type: box, position: [0.25, -0.28, 0.09], orientation: [0, 0, 0, 1],
         size: [0.18, 0.18, 0.18]}
