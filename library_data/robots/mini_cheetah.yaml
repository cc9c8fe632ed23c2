# MIT Mini Cheetah, as planned by DLC. SI units throughout (m, kg, kg·m², N·m, rad, rad/s, s).
# Leg order follows Cheetah-Software: 0 FR, 1 FL, 2 HR, 3 HL; joint order abad, hip, knee.
# Every value here is part of the robot-model hash stamped into C-space tables and plans.
name: mini_cheetah
planning:
  mass: 9.0                      # kg, single-rigid-body planning mass (paper; MIT convex MPC)
  inertia: [0.07, 0.26, 0.242]   # kg·m², body-frame diagonal Ixx, Iyy, Izz (paper)
  gravity: 9.81                  # m/s²
  friction_mu: 0.6               # planning friction coefficient
  min_joint_height: 0.02         # m, hip and knee must stay this far above the ground
geometry:
  hip_offset: [0.19, 0.049, 0.0] # m, abad joint from CoM; signs (±x front/hind, ±y left/right)
                                 # (Cheetah-Software MiniCheetah.h: _bodyLength/2, _bodyWidth/2)
  abad_link: 0.062               # m, l1: abad → hip offset along y (MiniCheetah.h _abadLinkLength)
  knee_offset_y: 0.004           # m, l4: extra y offset of the knee (MiniCheetah.h _kneeLinkY_offset)
  thigh: 0.209                   # m, l2: hip → knee (MiniCheetah.h _hipLinkLength)
  shank: 0.195                   # m, l3: knee → foot (MiniCheetah.h _kneeLinkLength)
  body_box: [0.38, 0.19, 0.10]   # m, length/width/height of the body box used for clearance
masses:                          # kg, for the multibody simulator (Cheetah-Software MiniCheetah.h)
  body: 3.3
  abad: 0.54
  hip: 0.634
  knee: 0.064
links:                           # multibody details used by the planner's flight model
  body_iyy: 0.036203             # kg·m², trunk pitch inertia (MiniCheetah.h bodyRotationalInertia)
  hip_com: [0.0, -0.02]          # m, thigh CoM (x, z) in the thigh frame, from the hip joint
  hip_iyy: 0.002103              # kg·m², thigh inertia about its CoM
  knee_com: [0.0, -0.061]        # m, shank CoM (x, z) in the shank frame, from the knee joint
  knee_iyy: 0.000248             # kg·m², shank inertia about its CoM
  abad_iyy: 0.00056              # kg·m², abad link (moves with the trunk in the sagittal plane)
  body_ixx: 0.011253             # kg·m², trunk roll inertia (MiniCheetah.h bodyRotationalInertia)
  abad_ixx: 0.000381             # kg·m², roll inertias of the links about their CoMs
  hip_ixx: 0.001983              #        (MiniCheetah.h abad/hip/knee RotationalInertia)
  knee_ixx: 0.000006
  body_izz: 0.042673             # kg·m², trunk yaw inertia (MiniCheetah.h bodyRotationalInertia)
  abad_izz: 0.000444             # kg·m², yaw inertias of the links about their CoMs
  hip_izz: 0.000408              #        (MiniCheetah.h abad/hip/knee RotationalInertia)
  knee_izz: 0.000245
limits:
  torque: [17.0, 17.0, 26.0]     # N·m abad, hip, knee (Cheetah-Software rt_spi hardware clamp)
  joint_speed: 27.0              # rad/s, every joint (CUHK Mini Cheetah fork)
  joint_min: [-1.0, -2.8, 0.3]   # rad, planning ranges abad, hip, knee (this project's choice:
  joint_max: [1.0, 1.7, 2.7]     #      the model itself has no stops)
stance:
  stand_joints: [0.0, -0.8, 1.6] # rad, nominal standing pose; the foot is ≈0.28 m under the hip
  tuck_joints: [0.0, -1.2, 2.4]  # rad, legs folded in flight: the foot ≈0.15 m under the hip
  landing_foot_lead: 0.06        # s, landing feet touch down vx·lead ahead of their hips, so a
                                 # robot arriving with forward speed does not tip over its feet
control:
  rate_hz: 500                   # robot control loop (dt = 2 ms), the plan's sample rate
