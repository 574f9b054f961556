# Model airplane (Miller et al. 2003, Fig. 5 and 7): three boxes for the fuselage, the wings and
# the tail plane. As in the paper the vertical tail fin has no box, so no grasps are planned on a
# minor part. Made by us: 400 mm long (nose at +x), 360 mm span, resting on its belly.
# airplane.ply is the true geometry (round fuselage, tapered wings, tail plane and fin);
# center_of_mass is that mesh's at uniform density.
units: m
frame: world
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
obstacles: []
