<!-- Tabletop arena shared by every task: floor, lights, a static table and fixed cameras.
     The table's pose and size are set by zarm_envs.scene.TabletopScene for each robot. -->
<mujoco model="tabletop">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="Euler" cone="pyramidal" solver="Newton">
    <flag warmstart="enable"/>
  </option>
  <size memory="4M"/>

  <visual>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.6 0.6 0.6" specular="0 0 0"/>
    <global offwidth="1280" offheight="960"/>
    <quality shadowsize="2048"/>
  </visual>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.65 0.78" rgb2="0.08 0.09 0.12" width="256" height="256"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.32 0.34 0.38" rgb2="0.26 0.28 0.31"
             width="256" height="256" mark="edge" markrgb="0.2 0.2 0.22"/>
    <material name="floor" texture="grid" texrepeat="8 8" reflectance="0.05"/>
    <material name="table" rgba="0.72 0.62 0.50 1" specular="0.1"/>
  </asset>

  <worldbody>
    <light name="key" directional="true" pos="0 0 4" dir="0 0 -1" diffuse="0.7 0.7 0.7" castshadow="false"/>
    <geom name="floor" type="plane" size="3 3 0.1" material="floor" condim="3"/>
    <body name="table">
      <geom name="table_top" type="box" size="0.25 0.35 0.2" material="table" mass="2000"/>
    </body>
  </worldbody>
</mujoco>
