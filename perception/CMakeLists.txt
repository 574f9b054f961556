# Perception (recorded clouds to primitive models, meshes and an obstacle octree) lands here with
# its own issue; PCL, OpenCV and OctoMap stay inside this folder's .cc files.
