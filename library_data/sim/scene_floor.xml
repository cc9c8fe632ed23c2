<!-- Flat floor scene: the floor plane lies one foot radius (0.019 m) below z = 0, so a foot sphere
     centred on the planner's foot point touches it at the planner's ground height z = 0. -->
<mujoco model="mini_cheetah_floor">
  <include file="mini_cheetah.xml"/>
  <!-- Elliptic friction cones with friction 10 times stiffer than the normal contact: MuJoCo's
       soft friction otherwise lets a foot creep under a steady push well inside the friction
       cone (1.4 cm in 1 s at 0.15 of the weight; 1.5 mm with these settings, tests/sim_test.cpp). -->
  <option timestep="0.001" gravity="0 0 -9.81" cone="elliptic" impratio="10"/>
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="2048"/>
    <!-- Brighter than MuJoCo's default headlight: the filmstrips are viewed on paper and screens. -->
    <headlight ambient="0.45 0.45 0.45" diffuse="0.65 0.65 0.65" specular="0.1 0.1 0.1"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.85 0.85 0.85" rgb2="0.7 0.7 0.7" width="512" height="512"/>
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0.05" emission="0.3"/>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.62 0.74 0.9" rgb2="0.97 0.97 1" width="256" height="256"/>
  </asset>
  <worldbody>
    <light pos="0 -1 3" dir="0 0.3 -1" diffuse="0.8 0.8 0.8" directional="true"/>
    <!-- solref 5 ms (MuJoCo's default: 20 ms), priority 1 so the floor's settings govern its
         contacts: at the default a foot loaded with 100 N sank 7.5 mm and its contact point crept
         at up to 0.15 m/s at the end of a push (simulator/src/terrain_scene.cpp, kTerrainContact). -->
    <geom name="floor" type="plane" pos="0 0 -0.019" size="5 5 0.1" material="grid" contype="1" conaffinity="1" friction="0.8 0.02 0.01" solref="0.005 1" priority="1"/>
  </worldbody>
</mujoco>
