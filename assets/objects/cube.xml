<!-- A 5 cm, 2 kg cube: the manipulated object of Push and PickAndPlace.
     The free joint is added by the task when it attaches the cube to the scene. -->
<mujoco model="cube">
  <asset>
    <material name="cube" rgba="0.15 0.35 0.85 1" specular="0.2"/>
  </asset>
  <worldbody>
    <body name="cube">
      <geom name="box" type="box" size="0.025 0.025 0.025" mass="2" condim="3"
            friction="1 0.005 0.0001" material="cube"/>
      <site name="center" type="sphere" size="0.005" rgba="1 0 0 0" group="4"/>
    </body>
  </worldbody>
  <sensor>
    <framepos name="pos" objtype="site" objname="center"/>
    <framelinvel name="linvel" objtype="site" objname="center"/>
    <frameangvel name="angvel" objtype="site" objname="center"/>
  </sensor>
</mujoco>
