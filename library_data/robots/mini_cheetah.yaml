# MIT Mini Cheetah: the one robot description the planner, the plan files and the simulator share.
# SI units throughout (m, kg, kg·m², N·m, rad, rad/s, s). Leg order follows Cheetah-Software:
# 0 FR, 1 FL, 2 HR, 3 HL; joint order abad, hip, knee. Every value is part of the robot-model hash
# stamped into C-space tables, library entries and plans. library_data/sim/mini_cheetah.xml is
# generated from this file (`dlc_model mjcf`); a test fails when the two differ.
name: mini_cheetah
planning:
  # The planning mass is not a key: it is the sum of the links and rotors below (8.912 kg, the
  # paper's "9 kg" to 1 %). The plane's planning inertia is the composite inertia of the
  # standing robot about the plane axis, computed from the same links.
  gravity: 9.81                  # m/s²
  friction_mu: 0.6               # planning friction coefficient
  min_joint_height: 0.02         # m, hip and knee must stay this far above the ground
geometry:
  hip_offset: [0.19, 0.049, 0.0] # m, abad joint from the trunk origin; signs ±x front/hind,
                                 # ±y left/right (MiniCheetah.h: _bodyLength/2, _bodyWidth/2)
  abad_link: 0.062               # m, l1: abad → hip offset along y (MiniCheetah.h _abadLinkLength)
  knee_offset_y: 0.004           # m, l4: extra y offset of the knee (MiniCheetah.h _kneeLinkY_offset)
  thigh: 0.209                   # m, l2: hip → knee (MiniCheetah.h _hipLinkLength)
  shank: 0.195                   # m, l3: knee → foot (MiniCheetah.h _kneeLinkLength)
  body_box: [0.38, 0.19, 0.10]   # m, trunk box (clearance checks and the simulator's collision box)
  foot_radius: 0.019             # m, foot sphere centred on the kinematic foot point
  thigh_radius: 0.016            # m, thigh capsule (simulator collision)
  shank_radius: 0.009            # m, shank capsule (simulator collision)
# Rigid links, each in its own frame about its own CoM, stated for the LEFT legs (FL, HL) as
# Cheetah-Software states them. Frames: trunk at the trunk origin (the abad joints are at
# ±hip_offset from it); abad at the abad joint, turning about +x; thigh at the hip joint (abad
# frame + (0, l1, 0)), turning about −y; shank at the knee (thigh frame + (0, l4, −l2)), turning
# about −y. At q = 0 every frame is parallel to the trunk's. Right legs mirror y: com.y → −com.y and
# the products Ixy, Iyz change sign (Ixz does not). Front and hind legs use the same link frames.
# inertia: [Ixx, Iyy, Izz, Ixy, Ixz, Iyz].
links:
  trunk:
    mass: 3.3                    # MiniCheetah.h bodyMass
    com: [0.0, 0.0, 0.0]
    inertia: [0.011253, 0.036203, 0.042673, 0.0, 0.0, 0.0]   # MiniCheetah.h bodyRotationalInertia
  abad:
    mass: 0.54
    com: [0.0, 0.036, 0.0]
    inertia: [0.000381, 0.000560, 0.000444, 0.000058, 0.00000045, 0.00000095]  # abadRotationalInertia
  thigh:
    mass: 0.634
    com: [0.0, 0.016, -0.02]
    # hipRotationalInertia's diagonal. Its products (245, 13, 1.5)e-6 are dropped: with them the
    # principal moments are (1791, 2295, 408)e-6, and 1791 + 408 < 2295 breaks the triangle
    # inequality, which no rigid body can; the diagonal alone satisfies it.
    inertia: [0.001983, 0.002103, 0.000408, 0.0, 0.0, 0.0]
  shank:
    mass: 0.064
    com: [0.0, 0.0, -0.061]
    # MiniCheetah.h gives diag(6, 248, 245)e-6 before a rotation RY(π/2), which swaps x and z: the
    # shank is a rod along its z axis, so its small moment is Izz.
    inertia: [0.000245, 0.000248, 0.000006, 0.0, 0.0, 0.0]
# Motor rotors (MiniCheetah.h): 0.055 kg each, inertia diag(33, 33, 63)e-6 about their own axis
# (63 about the spin axis), carried by the link named as carrier at location (carrier frame, left
# legs; x also changes sign for the hind legs' abad rotors). Their mass and locked inertia belong to
# the carrier link (in the planner's CoM and momentum and in the MJCF's inertials). Their spin
# relative to the carrier (gear_ratio × q̇) is the joint armature spin_inertia × gear_ratio² in
# the MJCF, which acts on the joint alone; it is neglected in the planner's momentum, as MuJoCo's
# armature neglects it (at 20 rad/s a knee rotor carries 63e-6 · 9.33 · 20 = 0.012 kg·m²/s).
rotors:
  mass: 0.055
  spin_inertia: 0.000063         # kg·m² about the rotor axis
  transverse_inertia: 0.000033   # kg·m² about the other two axes
  abad:  {carrier: trunk, location: [0.125, 0.049, 0.0], axis: x, gear_ratio: 6.0}
  hip:   {carrier: abad,  location: [0.0, 0.04, 0.0],    axis: y, gear_ratio: 6.0}
  knee:  {carrier: thigh, location: [0.0, 0.0, 0.0],     axis: y, gear_ratio: 9.33}
limits:
  torque: [17.0, 17.0, 26.0]     # N·m abad, hip, knee (Cheetah-Software rt_spi hardware clamp)
  joint_speed: 27.0              # rad/s, every joint (CUHK Mini Cheetah fork)
  joint_min: [-1.0, -2.8, 0.3]   # rad, planning ranges abad, hip, knee (this project's choice:
  joint_max: [1.0, 1.7, 2.7]     #      the robot itself has no stops; the MJCF carries them unlimited)
stance:
  stand_joints: [0.0, -0.8, 1.6] # rad, nominal standing pose; the foot is ≈0.28 m under the hip
  tuck_joints: [0.0, -1.2, 2.4]  # rad, legs folded in flight: the foot ≈0.15 m under the hip
  landing_foot_lead: 0.06        # s, landing feet touch down vx·lead ahead of their hips, so a
                                 # robot arriving with forward speed does not tip over its feet
control:
  rate_hz: 500                   # robot control loop (dt = 2 ms), the plan's sample rate
