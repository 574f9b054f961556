<?xml version="1.0"?>
<!--
  Barrett BH8 hand, written for primgrasp from Barrett's published dimensions
  (/work/shared/reference/barrett_hand.md). SI units: metres, radians.

  Frames (docs/hand.md):
  - palm (= the palm frame H): origin at the palm centre on the palm face, +z out of the palm
    (the approach direction), +x toward the thumb (finger 3). Fingers 1 and 2 sit on the -x side.
  - Every link frame is the frame of the joint that carries it. Along a finger, +x points from the
    joint toward the fingertip and the finger curls toward the link frame's +z (its inner side).

  Couplings:
  - f2_spread mimics f1_spread with multiplier 1; the two axes are opposite (f1 about -z, f2 about +z),
    so fingers 1 and 2 spread as mirror images about the x-z plane of H. The thumb does not spread.
  - Each distal joint mimics its proximal joint with multiplier 1/3; the fixed +40 deg bend of the
    distal link is in the joint origin, as the +5 deg lift of the proximal link is.

  Collision geometry is a set of convex primitives per link (the loader tessellates them). The limits'
  effort and velocity are required by the URDF schema; primgrasp does not use them.
-->
<robot name="barrett_bh8">

  <link name="palm">
    <!-- Palm body: cylinder of radius 44.5 mm from the palm face down to z = -83 mm. -->
    <collision>
      <origin xyz="0 0 -0.0415" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0445" length="0.083"/></geometry>
    </collision>
  </link>

  <!-- ============================ finger 1 (on -x, +y side) ============================ -->
  <joint name="f1_spread" type="revolute">
    <parent link="palm"/>
    <child link="f1_knuckle"/>
    <!-- Spread axis at (0, +25, -1) mm; at q = 0 the knuckle's +x points along -x of H. -->
    <origin xyz="0 0.025 -0.001" rpy="0 0 3.141592653589793"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="3.141592653589793" effort="1" velocity="1"/>
  </joint>

  <link name="f1_knuckle">
    <!-- Spread link, 47 x 25 x 25 mm, its top 1 mm below the palm face (partly inside the palm),
         so that the palm face, not the knuckle, is what an object meets first. -->
    <collision>
      <origin xyz="0.030 0 -0.0125" rpy="0 0 0"/>
      <geometry><box size="0.047 0.025 0.025"/></geometry>
    </collision>
  </link>

  <joint name="f1_proximal" type="revolute">
    <parent link="f1_knuckle"/>
    <child link="f1_proximal_link"/>
    <!-- 50 mm from the spread axis; the link rises 5 deg out of the palm plane at q = 0. -->
    <origin xyz="0.050 0 0" rpy="0 -0.08726646259971647 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="2.5132741228718345" effort="1" velocity="1"/>
  </joint>

  <link name="f1_proximal_link">
    <!-- 70 mm joint to joint, 27 (y) x 19 (z) mm, rounded around the distal joint. At its base
         a thinner hub (radius 5 mm) stands in for the rounded end: the simplified palm is a full
         cylinder, so a full-height base would sweep into it as the finger curls (the real palm
         is relieved there). The box starts 6 mm out so that nothing overlaps the palm up to
         about 110 deg of flexion. -->
    <collision>
      <origin xyz="0.038 0 0" rpy="0 0 0"/>
      <geometry><box size="0.064 0.027 0.019"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.005" length="0.027"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.070 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.027"/></geometry>
    </collision>
  </link>

  <joint name="f1_distal" type="revolute">
    <parent link="f1_proximal_link"/>
    <child link="f1_distal_link"/>
    <!-- The distal link is bent a further 40 deg toward the inner side at q = 0. -->
    <origin xyz="0.070 0 0" rpy="0 -0.6981317007977318 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.8377580409572782" effort="1" velocity="1"/>
    <mimic joint="f1_proximal" multiplier="0.3333333333333333" offset="0"/>
  </joint>

  <link name="f1_distal_link">
    <!-- 20 (y) x 23 (z) mm, tapering to a rounded tip; the shell reaches 57 mm, the fingertip
         point is at 55 mm (grasp.yaml). -->
    <collision>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <geometry><box size="0.044 0.020 0.023"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0465 0 0" rpy="0 0 0"/>
      <geometry><box size="0.005 0.018 0.016"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.049 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.008" length="0.018"/></geometry>
    </collision>
  </link>

  <!-- ============================ finger 2 (on -x, -y side) ============================ -->
  <joint name="f2_spread" type="revolute">
    <parent link="palm"/>
    <child link="f2_knuckle"/>
    <!-- Mirror image of f1_spread: axis +z, driven by f1_spread. -->
    <origin xyz="0 -0.025 -0.001" rpy="0 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="3.141592653589793" effort="1" velocity="1"/>
    <mimic joint="f1_spread" multiplier="1" offset="0"/>
  </joint>

  <link name="f2_knuckle">
    <collision>
      <origin xyz="0.030 0 -0.0125" rpy="0 0 0"/>
      <geometry><box size="0.047 0.025 0.025"/></geometry>
    </collision>
  </link>

  <joint name="f2_proximal" type="revolute">
    <parent link="f2_knuckle"/>
    <child link="f2_proximal_link"/>
    <origin xyz="0.050 0 0" rpy="0 -0.08726646259971647 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="2.5132741228718345" effort="1" velocity="1"/>
  </joint>

  <link name="f2_proximal_link">
    <collision>
      <origin xyz="0.038 0 0" rpy="0 0 0"/>
      <geometry><box size="0.064 0.027 0.019"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.005" length="0.027"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.070 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.027"/></geometry>
    </collision>
  </link>

  <joint name="f2_distal" type="revolute">
    <parent link="f2_proximal_link"/>
    <child link="f2_distal_link"/>
    <origin xyz="0.070 0 0" rpy="0 -0.6981317007977318 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.8377580409572782" effort="1" velocity="1"/>
    <mimic joint="f2_proximal" multiplier="0.3333333333333333" offset="0"/>
  </joint>

  <link name="f2_distal_link">
    <collision>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <geometry><box size="0.044 0.020 0.023"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0465 0 0" rpy="0 0 0"/>
      <geometry><box size="0.005 0.018 0.016"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.049 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.008" length="0.018"/></geometry>
    </collision>
  </link>

  <!-- ====================== finger 3, the thumb (on +x), no spread ====================== -->
  <joint name="f3_mount" type="fixed">
    <parent link="palm"/>
    <child link="f3_knuckle"/>
    <!-- The knuckle's +x along +x of H: the proximal joint is 50 mm from the palm centre. -->
    <origin xyz="0 0 -0.001" rpy="0 0 0"/>
  </joint>

  <link name="f3_knuckle">
    <collision>
      <origin xyz="0.030 0 -0.0125" rpy="0 0 0"/>
      <geometry><box size="0.047 0.025 0.025"/></geometry>
    </collision>
  </link>

  <joint name="f3_proximal" type="revolute">
    <parent link="f3_knuckle"/>
    <child link="f3_proximal_link"/>
    <origin xyz="0.050 0 0" rpy="0 -0.08726646259971647 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="2.5132741228718345" effort="1" velocity="1"/>
  </joint>

  <link name="f3_proximal_link">
    <collision>
      <origin xyz="0.038 0 0" rpy="0 0 0"/>
      <geometry><box size="0.064 0.027 0.019"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.005" length="0.027"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.070 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.027"/></geometry>
    </collision>
  </link>

  <joint name="f3_distal" type="revolute">
    <parent link="f3_proximal_link"/>
    <child link="f3_distal_link"/>
    <origin xyz="0.070 0 0" rpy="0 -0.6981317007977318 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.8377580409572782" effort="1" velocity="1"/>
    <mimic joint="f3_proximal" multiplier="0.3333333333333333" offset="0"/>
  </joint>

  <link name="f3_distal_link">
    <collision>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <geometry><box size="0.044 0.020 0.023"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0465 0 0" rpy="0 0 0"/>
      <geometry><box size="0.005 0.018 0.016"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.049 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.008" length="0.018"/></geometry>
    </collision>
  </link>

</robot>
