# Coffee mug (Miller et al. 2003, Fig. 3 and 5): a cylinder for the cup and a box for the handle.
# Made by us: 80 mm across, 100 mm tall, handle at +x. The table top is the plane z = 0.
# mug.ply is the true geometry (hollow, 4 mm wall, curved handle), from tools/make_object_meshes;
# center_of_mass is that mesh's, at uniform density (the hollow cup puts it low).
units: m
frame: world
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
obstacles: []
