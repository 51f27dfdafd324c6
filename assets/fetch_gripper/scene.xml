<!-- The Fetch-like hand alone, held pointing down above a floor, for viewing and for the model test.
     In the envs a mocap weld holds it (zarm_envs.robots.fetch_gripper adds the free joint and the weld). -->
<mujoco model="fetch_gripper scene">
  <include file="fetch_gripper.xml"/>

  <statistic center="0 0 0.02" extent="0.3"/>

  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <global azimuth="120" elevation="-20"/>
  </visual>

  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.55 0.65 0.78" rgb2="0.08 0.09 0.12" width="256" height="256"/>
    <texture type="2d" name="groundplane" builtin="checker" mark="edge" rgb1="0.32 0.34 0.38" rgb2="0.26 0.28 0.31"
             markrgb="0.2 0.2 0.22" width="300" height="300"/>
    <material name="groundplane" texture="groundplane" texuniform="true" texrepeat="5 5" reflectance="0.1"/>
  </asset>

  <worldbody>
    <light pos="0.3 -0.3 1.5" dir="-0.2 0.2 -1" directional="true"/>
    <geom name="floor" pos="0 0 -0.1" size="0 0 0.05" type="plane" material="groundplane"/>
  </worldbody>

  <keyframe>
    <key name="half_open" qpos="0.025 0.025" ctrl="0.025 0.025"/>
  </keyframe>
</mujoco>
