<!-- MIT Mini Cheetah for the DLC simulator, written from the published parameters
     (Cheetah-Software MiniCheetah.h; DESIGN.md section 2). SI units.
     Conventions match the planner: body x forward, y left, z up; legs FR, FL, HR, HL; joints abad
     (about body x), hip and knee (about -y, so positive hip swings the foot forward and positive
     knee bends it backwards, as in Cheetah-Software); q = 0 hangs the leg straight down.
     The base body origin is the planner's CoM; the feet are spheres centred on the kinematic
     foot point, so scenes put the floor one foot radius below z = 0.
     Masses: body 3.3 kg, per leg abad 0.54, hip 0.634, knee 0.064 kg (8.25 kg in total, the planner
     uses 9 kg). Rotor inertias appear as joint armature (rotor 33e-6/63e-6 kg m^2 times the
     gear ratio squared: 6 for abad and hip, 9.33 for the knee). -->
<mujoco model="mini_cheetah">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <joint damping="0.01" armature="0.0012" frictionloss="0.0"/>
    <geom contype="1" conaffinity="0" condim="3" friction="0.8 0.02 0.01" rgba="0.25 0.27 0.32 1"/>
    <motor ctrllimited="true"/>
  </default>
  <worldbody>
    <body name="trunk" pos="0 0 0.2815">
      <freejoint name="root"/>
      <inertial pos="0 0 0" mass="3.3" diaginertia="0.011253 0.036203 0.042673"/>
      <geom name="trunk" type="box" size="0.19 0.095 0.05" rgba="0.75 0.1 0.1 1"/>
      <site name="imu" pos="0 0 0"/>
      <body name="FR_abad" pos="0.190 -0.049 0">
        <joint name="FR_abad" axis="1 0 0"/>
        <inertial pos="0 -0.036 0" mass="0.54" diaginertia="0.000381 0.00056 0.000444"/>
        <geom type="cylinder" fromto="-0.03 -0.036 0 0.03 -0.036 0" size="0.035" rgba="0.2 0.2 0.2 1"/>
        <body name="FR_hip" pos="0 -0.062 0">
          <joint name="FR_hip" axis="0 -1 0"/>
          <inertial pos="0 -0.016 -0.02" mass="0.634" diaginertia="0.001983 0.002103 0.000408"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.209" size="0.016"/>
          <body name="FR_knee" pos="0 -0.004 -0.209">
            <joint name="FR_knee" axis="0 -1 0" armature="0.0029"/>
            <inertial pos="0 0 -0.061" mass="0.064" diaginertia="0.000006 0.000248 0.000245"/>
            <geom type="capsule" fromto="0 0 0 0 0 -0.176" size="0.009" rgba="0.6 0.6 0.6 1"/>
            <geom name="FR_foot" type="sphere" pos="0 0 -0.195" size="0.019" rgba="0.1 0.1 0.1 1"/>
          </body>
        </body>
      </body>
      <body name="FL_abad" pos="0.190 0.049 0">
        <joint name="FL_abad" axis="1 0 0"/>
        <inertial pos="0 0.036 0" mass="0.54" diaginertia="0.000381 0.00056 0.000444"/>
        <geom type="cylinder" fromto="-0.03 0.036 0 0.03 0.036 0" size="0.035" rgba="0.2 0.2 0.2 1"/>
        <body name="FL_hip" pos="0 0.062 0">
          <joint name="FL_hip" axis="0 -1 0"/>
          <inertial pos="0 0.016 -0.02" mass="0.634" diaginertia="0.001983 0.002103 0.000408"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.209" size="0.016"/>
          <body name="FL_knee" pos="0 0.004 -0.209">
            <joint name="FL_knee" axis="0 -1 0" armature="0.0029"/>
            <inertial pos="0 0 -0.061" mass="0.064" diaginertia="0.000006 0.000248 0.000245"/>
            <geom type="capsule" fromto="0 0 0 0 0 -0.176" size="0.009" rgba="0.6 0.6 0.6 1"/>
            <geom name="FL_foot" type="sphere" pos="0 0 -0.195" size="0.019" rgba="0.1 0.1 0.1 1"/>
          </body>
        </body>
      </body>
      <body name="HR_abad" pos="-0.190 -0.049 0">
        <joint name="HR_abad" axis="1 0 0"/>
        <inertial pos="0 -0.036 0" mass="0.54" diaginertia="0.000381 0.00056 0.000444"/>
        <geom type="cylinder" fromto="-0.03 -0.036 0 0.03 -0.036 0" size="0.035" rgba="0.2 0.2 0.2 1"/>
        <body name="HR_hip" pos="0 -0.062 0">
          <joint name="HR_hip" axis="0 -1 0"/>
          <inertial pos="0 -0.016 -0.02" mass="0.634" diaginertia="0.001983 0.002103 0.000408"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.209" size="0.016"/>
          <body name="HR_knee" pos="0 -0.004 -0.209">
            <joint name="HR_knee" axis="0 -1 0" armature="0.0029"/>
            <inertial pos="0 0 -0.061" mass="0.064" diaginertia="0.000006 0.000248 0.000245"/>
            <geom type="capsule" fromto="0 0 0 0 0 -0.176" size="0.009" rgba="0.6 0.6 0.6 1"/>
            <geom name="HR_foot" type="sphere" pos="0 0 -0.195" size="0.019" rgba="0.1 0.1 0.1 1"/>
          </body>
        </body>
      </body>
      <body name="HL_abad" pos="-0.190 0.049 0">
        <joint name="HL_abad" axis="1 0 0"/>
        <inertial pos="0 0.036 0" mass="0.54" diaginertia="0.000381 0.00056 0.000444"/>
        <geom type="cylinder" fromto="-0.03 0.036 0 0.03 0.036 0" size="0.035" rgba="0.2 0.2 0.2 1"/>
        <body name="HL_hip" pos="0 0.062 0">
          <joint name="HL_hip" axis="0 -1 0"/>
          <inertial pos="0 0.016 -0.02" mass="0.634" diaginertia="0.001983 0.002103 0.000408"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.209" size="0.016"/>
          <body name="HL_knee" pos="0 0.004 -0.209">
            <joint name="HL_knee" axis="0 -1 0" armature="0.0029"/>
            <inertial pos="0 0 -0.061" mass="0.064" diaginertia="0.000006 0.000248 0.000245"/>
            <geom type="capsule" fromto="0 0 0 0 0 -0.176" size="0.009" rgba="0.6 0.6 0.6 1"/>
            <geom name="HL_foot" type="sphere" pos="0 0 -0.195" size="0.019" rgba="0.1 0.1 0.1 1"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="FR_abad" joint="FR_abad" ctrlrange="-17 17"/>
    <motor name="FR_hip" joint="FR_hip" ctrlrange="-17 17"/>
    <motor name="FR_knee" joint="FR_knee" ctrlrange="-26 26"/>
    <motor name="FL_abad" joint="FL_abad" ctrlrange="-17 17"/>
    <motor name="FL_hip" joint="FL_hip" ctrlrange="-17 17"/>
    <motor name="FL_knee" joint="FL_knee" ctrlrange="-26 26"/>
    <motor name="HR_abad" joint="HR_abad" ctrlrange="-17 17"/>
    <motor name="HR_hip" joint="HR_hip" ctrlrange="-17 17"/>
    <motor name="HR_knee" joint="HR_knee" ctrlrange="-26 26"/>
    <motor name="HL_abad" joint="HL_abad" ctrlrange="-17 17"/>
    <motor name="HL_hip" joint="HL_hip" ctrlrange="-17 17"/>
    <motor name="HL_knee" joint="HL_knee" ctrlrange="-26 26"/>
  </actuator>
  <sensor>
    <framequat name="imu_quat" objtype="site" objname="imu"/>
    <gyro name="imu_gyro" site="imu"/>
  </sensor>
</mujoco>
