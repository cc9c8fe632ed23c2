<!-- mini_cheetah for the DLC simulator. GENERATED from library_data/robots/mini_cheetah.yaml by `dlc_model mjcf`: edit that file, not this one (a test fails when they differ).
     Body x forward, y left, z up; legs FR, FL, HR, HL; joints abad (about x), hip and knee
     (about -y); q = 0 hangs the leg straight down. The trunk body's origin is the robot
     file's trunk origin; the feet are spheres centred on the kinematic foot point, so
     scenes put the floor one foot radius below z = 0. Inertials are the published links
     with the rotors they carry (8.912000000000003 kg in all); the rotors' spin is the joints' armature
     (spin inertia x gear ratio^2). Joint ranges are the planning ranges, unlimited. -->
<mujoco model="mini_cheetah">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <joint damping="0.01" frictionloss="0.0"/>
    <geom contype="1" conaffinity="0" condim="3" friction="0.8 0.02 0.01" rgba="0.25 0.27 0.32 1"/>
    <motor ctrllimited="true"/>
  </default>
  <worldbody>
    <body name="trunk" pos="0 0 0.2814695105762548">
      <freejoint name="root"/>
      <inertial pos="0 0 0" mass="3.5200000000000005" fullinertia="0.01203322 0.039772499999999995 0.04677072 0 0 0"/>
      <geom name="trunk" type="box" size="0.19 0.095 0.05" rgba="0.75 0.1 0.1 1"/>
      <site name="imu" pos="0 0 0"/>
      <body name="FR_abad" pos="0.19 -0.049 0">
        <joint name="FR_abad" axis="1 0 0" range="-1 1" limited="false" armature="0.002268"/>
        <inertial pos="0 -0.03636974789915966 0" mass="0.5950000000000001" fullinertia="0.0004147986554621849 0.000623 0.0004777986554621849 -5.8e-05 4.5e-07 -9.5e-07"/>
        <geom type="cylinder" fromto="-0.03 -0.036 0 0.03 -0.036 0" size="0.035" rgba="0.2 0.2 0.2 1"/>
        <body name="FR_hip" pos="0 -0.062 0">
          <joint name="FR_hip" axis="0 -1 0" range="-2.8 1.7" limited="false" armature="0.002268"/>
          <inertial pos="0 -0.014722786647314948 -0.018403483309143685" mass="0.6890000000000001" fullinertia="0.002049199883889695 0.002186243831640058 0.0004539560522496371 0 0 -1.6195065312046444e-05"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.209" size="0.016"/>
          <body name="FR_knee" pos="0 -0.004 -0.209">
            <joint name="FR_knee" axis="0 -1 0" range="0.3 2.7" limited="false" armature="0.0054840807"/>
            <inertial pos="0 0 -0.061" mass="0.064" fullinertia="0.000245 0.000248 6e-06 0 0 0"/>
            <geom type="capsule" fromto="0 0 0 0 0 -0.17600000000000002" size="0.009" rgba="0.6 0.6 0.6 1"/>
            <geom name="FR_foot" type="sphere" pos="0 0 -0.195" size="0.019" rgba="0.1 0.1 0.1 1"/>
          </body>
        </body>
      </body>
      <body name="FL_abad" pos="0.19 0.049 0">
        <joint name="FL_abad" axis="1 0 0" range="-1 1" limited="false" armature="0.002268"/>
        <inertial pos="0 0.03636974789915966 0" mass="0.5950000000000001" fullinertia="0.0004147986554621849 0.000623 0.0004777986554621849 5.8e-05 4.5e-07 9.5e-07"/>
        <geom type="cylinder" fromto="-0.03 0.036 0 0.03 0.036 0" size="0.035" rgba="0.2 0.2 0.2 1"/>
        <body name="FL_hip" pos="0 0.062 0">
          <joint name="FL_hip" axis="0 -1 0" range="-2.8 1.7" limited="false" armature="0.002268"/>
          <inertial pos="0 0.014722786647314948 -0.018403483309143685" mass="0.6890000000000001" fullinertia="0.002049199883889695 0.002186243831640058 0.0004539560522496371 0 0 1.6195065312046444e-05"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.209" size="0.016"/>
          <body name="FL_knee" pos="0 0.004 -0.209">
            <joint name="FL_knee" axis="0 -1 0" range="0.3 2.7" limited="false" armature="0.0054840807"/>
            <inertial pos="0 0 -0.061" mass="0.064" fullinertia="0.000245 0.000248 6e-06 0 0 0"/>
            <geom type="capsule" fromto="0 0 0 0 0 -0.17600000000000002" size="0.009" rgba="0.6 0.6 0.6 1"/>
            <geom name="FL_foot" type="sphere" pos="0 0 -0.195" size="0.019" rgba="0.1 0.1 0.1 1"/>
          </body>
        </body>
      </body>
      <body name="HR_abad" pos="-0.19 -0.049 0">
        <joint name="HR_abad" axis="1 0 0" range="-1 1" limited="false" armature="0.002268"/>
        <inertial pos="0 -0.03636974789915966 0" mass="0.5950000000000001" fullinertia="0.0004147986554621849 0.000623 0.0004777986554621849 -5.8e-05 4.5e-07 -9.5e-07"/>
        <geom type="cylinder" fromto="-0.03 -0.036 0 0.03 -0.036 0" size="0.035" rgba="0.2 0.2 0.2 1"/>
        <body name="HR_hip" pos="0 -0.062 0">
          <joint name="HR_hip" axis="0 -1 0" range="-2.8 1.7" limited="false" armature="0.002268"/>
          <inertial pos="0 -0.014722786647314948 -0.018403483309143685" mass="0.6890000000000001" fullinertia="0.002049199883889695 0.002186243831640058 0.0004539560522496371 0 0 -1.6195065312046444e-05"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.209" size="0.016"/>
          <body name="HR_knee" pos="0 -0.004 -0.209">
            <joint name="HR_knee" axis="0 -1 0" range="0.3 2.7" limited="false" armature="0.0054840807"/>
            <inertial pos="0 0 -0.061" mass="0.064" fullinertia="0.000245 0.000248 6e-06 0 0 0"/>
            <geom type="capsule" fromto="0 0 0 0 0 -0.17600000000000002" size="0.009" rgba="0.6 0.6 0.6 1"/>
            <geom name="HR_foot" type="sphere" pos="0 0 -0.195" size="0.019" rgba="0.1 0.1 0.1 1"/>
          </body>
        </body>
      </body>
      <body name="HL_abad" pos="-0.19 0.049 0">
        <joint name="HL_abad" axis="1 0 0" range="-1 1" limited="false" armature="0.002268"/>
        <inertial pos="0 0.03636974789915966 0" mass="0.5950000000000001" fullinertia="0.0004147986554621849 0.000623 0.0004777986554621849 5.8e-05 4.5e-07 9.5e-07"/>
        <geom type="cylinder" fromto="-0.03 0.036 0 0.03 0.036 0" size="0.035" rgba="0.2 0.2 0.2 1"/>
        <body name="HL_hip" pos="0 0.062 0">
          <joint name="HL_hip" axis="0 -1 0" range="-2.8 1.7" limited="false" armature="0.002268"/>
          <inertial pos="0 0.014722786647314948 -0.018403483309143685" mass="0.6890000000000001" fullinertia="0.002049199883889695 0.002186243831640058 0.0004539560522496371 0 0 1.6195065312046444e-05"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.209" size="0.016"/>
          <body name="HL_knee" pos="0 0.004 -0.209">
            <joint name="HL_knee" axis="0 -1 0" range="0.3 2.7" limited="false" armature="0.0054840807"/>
            <inertial pos="0 0 -0.061" mass="0.064" fullinertia="0.000245 0.000248 6e-06 0 0 0"/>
            <geom type="capsule" fromto="0 0 0 0 0 -0.17600000000000002" size="0.009" rgba="0.6 0.6 0.6 1"/>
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
    <accelerometer name="imu_acc" site="imu"/>
  </sensor>
</mujoco>
