# Puma 560 arm: kinematics and collision geometry. SI units (m, rad). Format: docs/arm.md.
# Every field is required unless marked optional; an unknown field is an error.
#
# Kinematics: P. Corke's standard Denavit-Hartenberg parameters (Robotics Toolbox, mdl_puma560;
# /work/shared/reference/puma560.md). Joint i's transform is
#   A_i = Rz(theta_i) * Tz(d) * Tx(a) * Rx(alpha),   theta_i = q_i + theta_offset,
# and the flange pose in the base frame B (at the shoulder, +z up along joint 1) is
# X_BF = A_1 A_2 ... A_6. In this model F is at the wrist centre (d6 = 0): the real flange face is
# 56 mm further along +z_F, which link 6's geometry below covers; a tool mounts beyond it.
name: puma560

joints:
  - {name: waist,    d: 0,       a: 0,      alpha: 1.5707963267948966, theta_offset: 0,
     lower: -2.792526803190927, upper: 2.792526803190927}     # -160 .. 160 deg
  - {name: shoulder, d: 0,       a: 0.4318, alpha: 0,                  theta_offset: 0,
     lower: -0.7853981633974483, upper: 3.9269908169872414}   # -45 .. 225 deg
  - {name: elbow,    d: 0.15005, a: 0.0203, alpha: -1.5707963267948966, theta_offset: 0,
     lower: -3.9269908169872414, upper: 0.7853981633974483}   # -225 .. 45 deg
  - {name: wrist_1,  d: 0.4318,  a: 0,      alpha: 1.5707963267948966, theta_offset: 0,
     lower: -1.9198621771937625, upper: 2.9670597283903604}   # -110 .. 170 deg
  - {name: wrist_2,  d: 0,       a: 0,      alpha: -1.5707963267948966, theta_offset: 0,
     lower: -1.7453292519943295, upper: 1.7453292519943295}   # -100 .. 100 deg
  - {name: wrist_3,  d: 0,       a: 0,      alpha: 0,                  theta_offset: 0,
     lower: -4.642575810304916, upper: 4.642575810304916}     # -266 .. 266 deg

# Collision geometry: links[0] is the fixed base, in B; links[i] (i = 1..6) moves with joint i and
# is given in DH frame i (the frame A_1 ... A_i puts in B). Shapes as in the scene format
# (docs/model_format.md): sphere {radius}, cylinder {radius, height} along its +z, box {size} full
# sides; centred at `position`, turned by `orientation` [x, y, z, w] (optional, default identity).
links:
  - name: base            # the pedestal, from the floor (0.67 m below the shoulder) to the trunk
    shapes:
      - {type: cylinder, radius: 0.09, height: 0.5, position: [0, 0, -0.42]}
  - name: trunk           # frame 1: +y1 up, +z1 along the shoulder axis
    shapes:
      - {type: cylinder, radius: 0.08, height: 0.17, position: [0, -0.085, 0],
         orientation: [-0.7071067811865476, 0, 0, 0.7071067811865476]}   # axis along +y1
      - {type: sphere, radius: 0.09, position: [0, 0, 0]}                  # shoulder housing
  - name: upper_arm       # frame 2: origin at the elbow, +x2 from the shoulder to the elbow
    shapes:
      - {type: cylinder, radius: 0.06, height: 0.4318, position: [-0.2159, 0, 0],
         orientation: [0, 0.7071067811865476, 0, 0.7071067811865476]}    # axis along +x2
      - {type: cylinder, radius: 0.06, height: 0.21, position: [0, 0, 0.075]}  # elbow housing
  - name: forearm         # frame 3: +z3 from the elbow toward the wrist centre (at z3 = 0.4318)
    shapes:
      - {type: cylinder, radius: 0.05, height: 0.39, position: [0, 0, 0.145]}  # ends 9 cm short of the wrist
  - name: wrist_1_link    # frame 4: origin at the wrist centre, +z4 along joint 5
    shapes:
      - {type: sphere, radius: 0.045, position: [0, 0, 0]}   # the wrist housing around joint 5
  - name: wrist_2_link    # frame 5: origin at the wrist centre, +z5 along joint 6
    shapes: []
  - name: flange          # frame 6 = F: the wrist's last 56 mm to the flange face
    shapes:
      - {type: cylinder, radius: 0.035, height: 0.056, position: [0, 0, 0.028]}
