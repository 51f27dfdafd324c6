<!-- The Slide puck: a cylinder 5 cm across and 4 cm high, 2 kg, with low sliding friction (0.1), as
     FetchSlide-v4's. The free joint is added by the task when it attaches the puck to the scene. -->
<mujoco model="puck">
  <asset>
    <material name="puck" rgba="0.85 0.35 0.15 1" specular="0.2"/>
  </asset>
  <worldbody>
    <body name="puck">
      <geom name="cylinder" type="cylinder" size="0.025 0.02" mass="2" condim="3"
            friction="0.1 0.005 0.0001" material="puck"/>
      <site name="center" type="sphere" size="0.005" rgba="1 0 0 0" group="4"/>
    </body>
  </worldbody>
  <sensor>
    <framepos name="pos" objtype="site" objname="center"/>
    <framelinvel name="linvel" objtype="site" objname="center"/>
    <frameangvel name="angvel" objtype="site" objname="center"/>
  </sensor>
</mujoco>
