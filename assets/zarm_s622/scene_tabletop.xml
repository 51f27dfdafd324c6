<!-- The Z-Arm S622 with its Z-EFG-100 gripper on the envs' table (zarm_envs.envs.zarm.ZARM_TABLE):
     0.85 x 0.90 m, top at z = 0 (the base frame's xy plane), the base 0.15 m from its +x edge.
     Physics options as the envs run the arm: 2 ms steps, implicitfast (the servos' velocity gains are stiff).
     Open it with `python -m mujoco.viewer --mjcf=assets/zarm_s622/scene_tabletop.xml`; the `home` keyframe
     puts the tool axis down with the TCP 0.10 m above the table. tests/test_zarm_s622_z_efg_100.py keeps the
     table and the options equal to the envs'. -->
<mujoco model="zarm_s622_z_efg_100 tabletop scene">
  <include file="zarm_s622_z_efg_100.xml"/>

  <option timestep="0.002" integrator="implicitfast"/>

  <statistic center="-0.3 0 0.2" extent="1.0"/>

  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <global azimuth="150" elevation="-25"/>
  </visual>

  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.55 0.65 0.78" rgb2="0.08 0.09 0.12" width="256" height="256"/>
    <texture type="2d" name="groundplane" builtin="checker" mark="edge" rgb1="0.32 0.34 0.38" rgb2="0.26 0.28 0.31"
             markrgb="0.2 0.2 0.22" width="300" height="300"/>
    <material name="groundplane" texture="groundplane" texuniform="true" texrepeat="5 5" reflectance="0.1"/>
    <material name="table" rgba="0.72 0.62 0.50 1" specular="0.1"/>
  </asset>

  <worldbody>
    <light pos="0 0 2" dir="0 0 -1" directional="true"/>
    <geom name="floor" pos="0 0 -0.75" size="0 0 0.05" type="plane" material="groundplane"/>
    <body name="table" pos="-0.275 0 -0.375">
      <geom name="table_top" type="box" size="0.425 0.45 0.375" material="table" mass="2000"/>
    </body>
  </worldbody>
</mujoco>
