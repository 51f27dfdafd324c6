<!-- The Z-EFG-100 gripper alone, standing on its mounting face on a floor, for viewing and for the model
     test. In the envs it hangs from the Z-Arm S622's flange (../zarm_s622/zarm_s622_z_efg_100.xml). -->
<mujoco model="z_efg_100 scene">
  <include file="z_efg_100.xml"/>

  <statistic center="0 0 0.12" extent="0.35"/>

  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <global azimuth="140" elevation="-20"/>
  </visual>

  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.55 0.65 0.78" rgb2="0.08 0.09 0.12" width="256" height="256"/>
    <texture type="2d" name="groundplane" builtin="checker" mark="edge" rgb1="0.32 0.34 0.38" rgb2="0.26 0.28 0.31"
             markrgb="0.2 0.2 0.22" width="300" height="300"/>
    <material name="groundplane" texture="groundplane" texuniform="true" texrepeat="5 5" reflectance="0.1"/>
  </asset>

  <worldbody>
    <light pos="0 0 1.5" dir="0 0 -1" directional="true"/>
    <geom name="floor" size="0 0 0.05" type="plane" material="groundplane"/>
  </worldbody>

  <keyframe>
    <key name="half_open" qpos="0.025 0.025" ctrl="0.025"/>
  </keyframe>
</mujoco>
