# Motion catalogue: one entry per motion. The robot starts standing in its stand pose with the CoM
# above the world origin, on the start ground. Units: m, rad, s.
#
# Each motion is a template in its jump plane (common/include/dlc/jump_plane.hpp), in plane
# coordinates: u along the plane's direction e_u (from the start CoM), z height, θ the body's
# rotation about the plane axis a = e_z × e_u.
# plane:      sagittal (e_u = +x, θ = pitch, default) | coronal (e_u = +y, θ = −roll)
# mirror:     the template may also run in the plane turned by π (e_u = −x or −y); the planner
#             picks the one the target fits (a side jump to the right, a left side-flip)
# schedule:   four_then_rear   four feet [0,t1] → rear pair [t1,t2] → flight [t2,t3]
#             four_then_front  four feet [0,t1] → front pair [t1,t2] → flight (rear jump)
#             four_then_four   four feet [0,t1] → four feet [t1,t2] (min-norm force, linear
#                              front/rear split fixed by the θ conditions) → flight
#             "front" is the pair at larger u, "rear" the other (the left/right pair in the
#             coronal plane)
# landing:    four_feet | rear_pair   which feet must reach the ground at the target
# waypoint_modes: C-space contact mode of s(t1/2), s(t1), s(t2)
# t_space:    bounds of the phase durations T1, T2, T3 (T3 ignored when the apex fixes it)
# search_window: the motion's part of the C-space for s(t1/2), s(t1), s(t2): u, z, θ relative to
#             the stand-pose CoM and the start ground (optional; default the whole C-space)
# range:      target in plane coordinates (z and apex above the landing ground); a range with
#             min == max pins the field; turn (optional, rad): how far the jump plane may turn off
#             the base plane towards a target off it (default 0: the base plane only)
# default:    world-frame target (x, y, z, roll, pitch, yaw, apex; missing fields are 0)
# energy_ref: J, scale of the energy term (fitness = ζ / (ζ + energy_ref) once feasible)
# max_touchdown_pitch_rate: rad/s, the θ rate at touchdown the landing can absorb (optional)
# terrain:    a platform motion's default terrain: ground_land (landing ground height), edge (u
#             where it begins), range_ground_land (documented heights) (optional)
# obstacles:  a window motion's default rectangles {u, z} in the plane (optional; a request's own
#             obstacles replace them)
# swing:      leg swing in the air as shares of each leg's time in the air: tuck, hold, extend
#             (the rest held at the landing pose) (optional; default 0.4, 0, 0.4); pose: the
#             folded [abad, hip, knee] held in the air, rad, inside the joint ranges (optional;
#             default the robot's stance.tuck_joints)
# landing_foot_lead: s, landing feet touch down speed·lead ahead of their hips (optional)
# obstacle_clearance: m kept between the robot (body box, leg links) and the obstacles (optional,
#             default 0): room for the difference between the planned and the flown trajectory
# torque_reserve: share of each torque limit the plan leaves to the controller's feedback
#             (optional, default 0): a push planned to the limit saturates and falls short
# landing_foot_spread: m, landing feet touch down this much further out to the side than under
#             their hips (optional; default 0)
# min_population: DE population NP at least this for the motion (optional; default: the
#             request's, 32), for a motion that plans cold over a wide range
#
# The robot these motions are tuned for: the planner loads robots/<robot>.yaml and the C-space
# tables cspace/<robot>/, the simulator sim/<robot>.xml (docs/architecture.md, "Another robot").
robot: mini_cheetah
motions:
  front_jump:
    description: forward jump, rear legs push last
    schedule: four_then_rear
    landing: four_feet
    waypoint_modes: [four_feet, four_feet, rear_pair]
    t_space: {T1: [0.10, 0.60], T2: [0.05, 0.45], T3: [0.10, 0.55]}
    search_window:
      - {u: [-0.10, 0.10], z: [0.15, 0.32], theta: [-0.5, 0.4]}
      - {u: [-0.25, 0.05], z: [0.15, 0.35], theta: [-0.6, 0.4]}
      - {u: [-0.10, 0.20], z: [0.28, 0.50], theta: [-1.2, 0.2]}
    # turn: headings up to 0.35 rad off the base plane; further off, one foot carries most of the
    # push (docs/motions.md).
    range: {u: [0.2, 0.8], z: [0.2, 0.35], theta: [0.0, 0.0], turn: 0.35}
    default: {x: 0.6, z: 0.28, pitch: 0.0}
    energy_ref: 50
    liftoff_lead: 0.002  # s (docs/motions.md, "Lift-off lead")
  window_jump:
    description: forward jump through the paper's 0.3 m window (opening 0.22-0.52 m) in a wall 0.6 m ahead, planned with 2 cm clearance
    schedule: four_then_four  # both pairs push to the end: the body leaves level, not nose-up
    landing: four_feet
    waypoint_modes: [four_feet, four_feet, four_feet]
    t_space: {T1: [0.10, 0.60], T2: [0.05, 0.40], T3: [0.20, 0.55]}
    # The third window reaches down to z 0.15 at take-off: the plans that cross the window take
    # off low (z 0.18-0.21) with a steep push.
    search_window:
      - {u: [-0.10, 0.10], z: [0.15, 0.32], theta: [-0.4, 0.4]}
      - {u: [-0.20, 0.20], z: [0.10, 0.32], theta: [-0.5, 0.3]}
      - {u: [-0.10, 0.30], z: [0.15, 0.42], theta: [-0.4, 0.3]}
    # The whole robot must cross the wall in flight: the front feet after their fold (the wall
    # 0.6 m ahead gives it time), the hind knees (which trail 0.2 m behind the hips) before
    # touchdown, so the jump is long: on a shorter one the extending hind legs clip the sill's
    # far corner.
    range: {u: [1.20, 1.30], z: [0.25, 0.30], theta: [0.0, 0.0]}
    default: {x: 1.25, z: 0.28, pitch: 0.0}
    obstacles:  # a wall 5 cm thick: below the sill and above the lintel, a 0.3 m opening
      - {u: [0.60, 0.65], z: [-0.1, 0.22]}
      - {u: [0.60, 0.65], z: [0.52, 1.50]}
    # Legs folded tighter than the robot's tuck pose (knee 2.45 rad: the foot 0.12 m under the
    # hip, not 0.15; hip -1.6 puts the knee level with the hip), held while the wall passes
    # under the legs; a faster or tighter fold drives the knees to their velocity limit.
    swing:
      tuck: 0.3
      hold: 0.45
      extend: 0.25
      pose: [0.0, -1.6, 2.45]
    energy_ref: 50
    min_population: 48  # a cold start (the window jump has no library entries)
    restart_generations: 60  # DE restart when stalled (docs/motions.md, "Restarts")
    # Room for the flown jump's difference from the plan (docs/motions.md, "The window jump"):
    # 2 cm from the obstacles, and a tenth of the torque limits left to the controller (a push
    # that saturates the hips flies low and the hind legs catch the sill).
    obstacle_clearance: 0.02
    torque_reserve: 0.1
    liftoff_lead: 0.006  # s (docs/motions.md, "Lift-off lead")
  rear_jump:
    description: backward jump, front legs push last (the front jump mirrored)
    schedule: four_then_front
    landing: four_feet
    waypoint_modes: [four_feet, four_feet, front_pair]
    t_space: {T1: [0.10, 0.60], T2: [0.05, 0.45], T3: [0.10, 0.55]}
    search_window:
      - {u: [-0.10, 0.10], z: [0.15, 0.32], theta: [-0.4, 0.5]}
      - {u: [-0.05, 0.25], z: [0.15, 0.35], theta: [-0.4, 0.6]}
      - {u: [-0.20, 0.10], z: [0.28, 0.50], theta: [-0.2, 1.2]}
    range: {u: [-0.5, -0.1], z: [0.2, 0.35], theta: [0.0, 0.0], turn: 0.35}  # as the front jump's
    default: {x: -0.3, z: 0.28, pitch: 0.0}
    energy_ref: 50
  vertical_jump:
    description: four-leg vertical jump to an apex height, landing in place
    schedule: four_then_four
    landing: four_feet
    waypoint_modes: [four_feet, four_feet, four_feet]
    t_space: {T1: [0.10, 0.60], T2: [0.05, 0.40], T3: [0.10, 0.75]}
    search_window:
      - {u: [-0.08, 0.08], z: [0.18, 0.32], theta: [-0.4, 0.4]}
      - {u: [-0.08, 0.12], z: [0.10, 0.32], theta: [-0.5, 0.3]}
      - {u: [-0.08, 0.12], z: [0.22, 0.36], theta: [-0.2, 0.2]}
    range: {u: [0.0, 0.0], z: [0.2, 0.35], theta: [0.0, 0.0], apex: [0.4, 0.8]}
    default: {x: 0.0, z: 0.28, pitch: 0.0, apex: 0.6}
    energy_ref: 50
  backflip:
    description: back-flip, rear legs push last, full turn nose-up (pitch 0 → -2π)
    schedule: four_then_rear
    landing: four_feet
    waypoint_modes: [four_feet, four_feet, rear_pair]
    t_space: {T1: [0.10, 0.60], T2: [0.05, 0.50], T3: [0.20, 0.75]}
    search_window:
      - {u: [-0.10, 0.10], z: [0.15, 0.32], theta: [-0.5, 0.4]}
      - {u: [-0.25, 0.05], z: [0.15, 0.35], theta: [-0.6, 0.4]}
      - {u: [-0.35, -0.05], z: [0.35, 0.58], theta: [-1.8, -0.8]}
    range: {u: [-0.3, 0.1], z: [0.2, 0.3], theta: [-6.283185307179586, -6.283185307179586]}
    default: {x: -0.1, z: 0.26, pitch: -6.283185307179586}
    energy_ref: 80
    max_touchdown_pitch_rate: 10.0  # faster flips tumble on landing (simulator)
  two_leg_jump:
    description: rear up and jump onto the hind legs, landing pitch -π/2
    schedule: four_then_rear
    landing: rear_pair
    waypoint_modes: [four_feet, four_feet, rear_pair]
    t_space: {T1: [0.10, 0.60], T2: [0.05, 0.45], T3: [0.10, 0.50]}
    search_window:
      - {u: [-0.10, 0.10], z: [0.15, 0.32], theta: [-0.5, 0.4]}
      - {u: [-0.25, 0.05], z: [0.15, 0.35], theta: [-0.6, 0.3]}
      - {u: [-0.25, -0.02], z: [0.35, 0.52], theta: [-1.2, -0.3]}
    range: {u: [-0.2, 0.2], z: [0.4, 0.55], theta: [-1.5707963267948966, -1.5707963267948966]}
    default: {x: 0.0, z: 0.45, pitch: -1.5707963267948966}
    energy_ref: 60
    max_touchdown_pitch_rate: 1.8  # faster nose-up rates carry the robot over its hind feet onto its back (simulator)
  side_jump:
    description: sideways jump in the coronal plane, the trailing pair (right pair for a jump to the left) pushes last
    plane: coronal
    mirror: true  # a jump to the right is the jump to the left mirrored
    schedule: four_then_rear
    landing: four_feet
    waypoint_modes: [four_feet, four_feet, rear_pair]
    # T2 at most 0.22 s: on the trailing pair alone the support is a line along the body, the roll
    # about it is not held by the joint targets, and its error grows with the stance time
    # (simulator; docs/motions.md, "The side jump").
    t_space: {T1: [0.10, 0.80], T2: [0.05, 0.22], T3: [0.10, 0.55]}
    search_window:  # where the library's feasible solutions lie, with a margin
      - {u: [-0.06, 0.05], z: [0.16, 0.35], theta: [-0.9, 0.8]}
      - {u: [-0.12, 0.04], z: [0.12, 0.33], theta: [-0.9, 0.7]}
      - {u: [-0.12, 0.10], z: [0.17, 0.42], theta: [-1.1, 0.8]}
    range: {u: [0.0, 0.4], z: [0.2, 0.35], theta: [0.0, 0.0]}
    default: {y: 0.3, z: 0.28}
    energy_ref: 50
    landing_foot_lead: 0.10  # s per m/s: a sideways landing needs its feet further out
    landing_foot_spread: 0.03  # a wider base for the roll error left at touchdown
    max_touchdown_pitch_rate: 1.0  # faster rolls tip the robot over its narrow base
    min_population: 48  # a cold start with the short trailing-pair stance needs a wider first population
  side_flip:
    description: side-flip, a full roll over the side of the pair that pushes last (roll ±2π)
    plane: coronal
    mirror: true  # roll +2π in the plane e_u = +y, the paper's left flip (roll −2π) mirrored
    schedule: four_then_rear
    landing: four_feet
    waypoint_modes: [four_feet, four_feet, rear_pair]
    t_space: {T1: [0.10, 0.80], T2: [0.05, 0.50], T3: [0.20, 0.75]}
    search_window:
      - {u: [-0.10, 0.10], z: [0.15, 0.32], theta: [-0.5, 0.5]}
      - {u: [-0.20, 0.10], z: [0.15, 0.35], theta: [-0.6, 0.6]}
      - {u: [-0.25, 0.05], z: [0.25, 0.45], theta: [-1.4, 0.1]}
    range: {u: [-0.3, 0.3], z: [0.2, 0.3], theta: [-6.283185307179586, -6.283185307179586]}
    default: {y: 0.0, z: 0.26, roll: -6.283185307179586}
    energy_ref: 80
    restart_generations: 60  # DE restart when stalled (docs/motions.md, "Restarts")
    max_touchdown_pitch_rate: 10.0
    # A flip lands still rolling, and the multibody robot's roll at touchdown is off the plan's:
    # feet under the hips (0.23 m apart) are too narrow a base, so they land 0.15 m further out
    # each side (docs/motions.md, "The side-flip").
    landing_foot_spread: 0.15
    # Fold fast and hold the fold: the last pair leaves with its abad turning fast, and the
    # default 40 % fold overshoots the abad range.
    swing:
      tuck: 0.2
      hold: 0.2
      extend: 0.4
  desk_jump:
    description: front jump up onto a desk (the front jump with a landing ground up to 0.4 m higher)
    schedule: four_then_rear
    landing: four_feet
    waypoint_modes: [four_feet, four_feet, rear_pair]
    t_space: {T1: [0.10, 0.60], T2: [0.05, 0.45], T3: [0.10, 0.55]}
    search_window:
      - {u: [-0.10, 0.10], z: [0.15, 0.32], theta: [-0.5, 0.4]}
      - {u: [-0.25, 0.05], z: [0.15, 0.35], theta: [-0.6, 0.4]}
      - {u: [-0.10, 0.20], z: [0.30, 0.50], theta: [-1.2, 0.2]}
    range: {u: [0.55, 0.75], z: [0.24, 0.32], theta: [0.0, 0.0]}
    default: {x: 0.65, z: 0.28}
    terrain: {ground_land: 0.3, edge: 0.35, range_ground_land: [0.1, 0.4]}
    energy_ref: 60
    # Plans cold like the platform back-flip (no library entries for a terrain), so it needs a
    # wider first population (docs/motions.md, "The desk jump").
    min_population: 48
  platform_backflip:
    description: back-flip down from a platform behind the edge (the paper landed one from 0.34 m)
    schedule: four_then_rear
    landing: four_feet
    waypoint_modes: [four_feet, four_feet, rear_pair]
    t_space: {T1: [0.10, 0.60], T2: [0.05, 0.30], T3: [0.20, 0.75]}  # a longer rear-pair stance loses the backward speed in the simulator
    search_window:
      - {u: [-0.10, 0.10], z: [0.15, 0.32], theta: [-0.5, 0.4]}
      - {u: [-0.25, 0.05], z: [0.15, 0.35], theta: [-0.6, 0.4]}
      - {u: [-0.35, -0.05], z: [0.35, 0.58], theta: [-1.8, -0.8]}
    range: {u: [-0.58, -0.48], z: [0.22, 0.3], theta: [-6.283185307179586, -6.283185307179586]}  # clear of the edge: the front feet land 0.1 m past it or more
    default: {x: -0.53, z: 0.26, pitch: -6.283185307179586}
    terrain: {ground_land: -0.3, edge: -0.23, range_ground_land: [-0.34, -0.2]}
    energy_ref: 80
    max_touchdown_pitch_rate: 10.0
    # Plans cold (no library entries for a terrain): a wider first population gets stuck less
    # often (docs/motions.md, "The platform back-flip").
    min_population: 48
  yaw_spin:
    description: a jump in place turning about the vertical (the paper's yaw spin of π); tangential foot forces make the yaw torque
    plane: yaw
    schedule: four_then_four
    landing: four_feet
    waypoint_modes: [four_feet, four_feet, four_feet]
    t_space: {T1: [0.10, 0.60], T2: [0.05, 0.40], T3: [0.15, 0.60]}
    range: {u: [0.0, 0.0], z: [0.24, 0.32], theta: [-3.141592653589793, 3.141592653589793]}
    default: {z: 0.28, yaw: 3.141592653589793}
    energy_ref: 60
