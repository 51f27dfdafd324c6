<!-- The Z-Arm S622 alone on a floor, for viewing and for the model test. The servos' velocity gains are
     stiff: as the envs do, integrate them implicitly (explicit Euler diverges within 25 ms under random
     set-points). The arm with its gripper on the envs' table: scene_tabletop.xml. -->
<mujoco model="zarm_s622 scene">
  <include file="zarm_s622.xml"/>

  <option timestep="0.002" integrator="implicitfast"/>

  <statistic center="-0.25 0 0.3" extent="0.9"/>

  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <global azimuth="150" elevation="-20"/>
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
</mujoco>
