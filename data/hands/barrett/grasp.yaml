# Barrett BH8 hand: what the grasp planner needs beyond the kinematic tree in hand.urdf.
# SI units (m, rad). Format: docs/hand.md. Every field is required unless marked optional;
# an unknown field is an error.
name: barrett_bh8

# The palm frame H: origin at the palm centre on the palm face, +z out of the palm (the approach
# direction), +x toward the thumb. Given in the frame of the URDF root link, which must be `link`.
palm_frame:
  link: palm
  xyz: [0, 0, 0]            # p_LH (m); optional, default 0
  quat_xyzw: [0, 0, 0, 1]   # R_LH; optional, default identity

# The motors, in the order of every DOF vector (`primgrasp hand --dofs spread,f1,f2,f3`).
# A DOF drives its joint; its limits are that joint's URDF limits. Every other moving joint must
# mimic (directly or through a chain) one of these joints.
dofs:
  - {name: spread, joint: f1_spread}    # f2_spread mimics it; the thumb does not spread
  - {name: f1_flex, joint: f1_proximal}
  - {name: f2_flex, joint: f2_proximal}
  - {name: f3_flex, joint: f3_proximal}  # finger 3 is the thumb

# Each finger: its flexion joints (the distal joint must mimic the proximal one; the multiplier is
# the finger's coupling ratio) and the fingertip point p_LT in the frame of tip_link.
fingers:
  - {name: f1, proximal_joint: f1_proximal, distal_joint: f1_distal, tip_link: f1_distal_link,
     p_LT: [0.055, 0, 0]}
  - {name: f2, proximal_joint: f2_proximal, distal_joint: f2_distal, tip_link: f2_distal_link,
     p_LT: [0.055, 0, 0]}
  - {name: f3, proximal_joint: f3_proximal, distal_joint: f3_distal, tip_link: f3_distal_link,
     p_LT: [0.055, 0, 0]}

# Breakaway: when a proximal link is blocked, its joint stops and the distal joint keeps closing
# until the distal link is blocked or reaches its limit. A blocked distal link stops the finger.
breakaway: true

# The preshapes of the paper's Fig. 2, as values of every DOF above (rad).
preshapes:
  spherical:     {spread: 1.0471975511965976, f1_flex: 0, f2_flex: 0, f3_flex: 0}  # 60 deg: 120 deg apart
  cylindrical:   {spread: 0, f1_flex: 0, f2_flex: 0, f3_flex: 0}  # fingers 1, 2 opposite the thumb
  # 77.673 deg: each fingertip 12 mm from the palm's y-z plane, so the tips meet in opposition
  # (fingers 1 and 2 at y = +-25 mm pass beside the thumb at y = 0 without touching it).
  precision_tip: {spread: 0, f1_flex: 1.3556492293357723, f2_flex: 1.3556492293357723,
                  f3_flex: 1.3556492293357723}
  # Beyond the paper, for objects on a table (the planner's support rules, docs/planner.md): every
  # finger at 55 deg of flexion, where its tip reaches deepest (108 mm in front of the palm). Coming
  # from above, the tips touch the table first; closing from here lifts them, so the table cannot
  # block the fingers and they close under the object's widest part.
  cylindrical_claw: {spread: 0, f1_flex: 0.95993108859688125, f2_flex: 0.95993108859688125,
                     f3_flex: 0.95993108859688125}
  spherical_claw:   {spread: 1.0471975511965976, f1_flex: 0.95993108859688125,
                     f2_flex: 0.95993108859688125, f3_flex: 0.95993108859688125}
  hook:          {spread: 0, f1_flex: 1.5707963267948966, f2_flex: 1.5707963267948966,
                  f3_flex: 1.5707963267948966}  # proximal 90 deg; the palm is not used

# Link materials: `default` for every link, unless a link gives its own `material`, which then stays
# when the user picks another option (--hand-material).
materials:
  default: plastic
  options: [plastic, rubber]

# Every URDF link, with whether it may make contact with the object (its contacts count toward the
# grasp; a touch by any other link is a collision).
links:
  palm:             {contact: true, material: plastic}  # the palm is plastic on every BH8
  f1_knuckle:       {contact: false}
  f1_proximal_link: {contact: true}
  f1_distal_link:   {contact: true}
  f2_knuckle:       {contact: false}
  f2_proximal_link: {contact: true}
  f2_distal_link:   {contact: true}
  f3_knuckle:       {contact: false}
  f3_proximal_link: {contact: true}
  f3_distal_link:   {contact: true}
