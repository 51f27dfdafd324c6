<!-- Fetch-like parallel gripper, built from primitives (no Fetch mesh is used).

     Frame: the body frame is world-aligned when the gripper points down: z up, fingers hang
     along -z and slide along +-y. Numbers follow the facts of Fetch v4 (shared/reference/fetch-v4.md):
     finger boxes 77 x 14 x 27 mm, slide range 0..0.05 m, finger joints with armature 100 and
     damping 1000, position actuators kp 30000 over ctrlrange 0..0.2, finger friction (1, 0.05, 0.01)
     and condim 4, and the grip site 20 mm below the finger centres. The hand's rotational inertia
     (0.2 kg m^2) is what the anchor's hand carries (its finger bodies have 0.1 each); the mocap weld
     is soft in proportion to inertia, so a lighter hand tilts by 10 deg when it pushes the cube.

     The free joint, the mocap body and the mocap weld are added by
     zarm_envs.robots.fetch_gripper.FetchGripper when it attaches this model to a scene. -->
<mujoco model="fetch_gripper">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="fetch_gripper">
      <geom margin="0.001" solimp="0.99 0.99 0.01" solref="0.01 1" rgba="0.36 0.36 0.38 1"/>
      <default class="finger">
        <joint type="slide" range="0 0.05" armature="100" damping="1000"
               solreflimit="0.01 1" solimplimit="0.99 0.999 0.01"/>
        <geom type="box" size="0.0135 0.007 0.0385" condim="4" friction="1 0.05 0.01"
              rgba="0.25 0.25 0.27 1"/>
        <position kp="30000" ctrlrange="0 0.2"/>
      </default>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" mass="0"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="hand" childclass="fetch_gripper">
      <inertial pos="0 0 0.05" mass="1.5175" diaginertia="0.2 0.2 0.2"/>
      <geom name="palm" type="box" pos="0 0 0.0585" size="0.03 0.055 0.02"/>
      <geom name="wrist" class="visual" type="cylinder" pos="0 0 0.1" size="0.035 0.022"
            rgba="0.09 0.5 0.77 1"/>
      <site name="grip" pos="0 0 -0.02" size="0.01" rgba="1 0 0 0" group="4"/>
      <body name="right_finger" pos="0 0.0159 0">
        <inertial pos="0 -0.008 0" mass="0.1" diaginertia="5e-5 5e-5 5e-5"/>
        <joint name="right_finger" class="finger" axis="0 1 0"/>
        <geom name="right_finger" class="finger" pos="0 -0.008 0"/>
      </body>
      <body name="left_finger" pos="0 -0.0159 0">
        <inertial pos="0 0.008 0" mass="0.1" diaginertia="5e-5 5e-5 5e-5"/>
        <joint name="left_finger" class="finger" axis="0 -1 0"/>
        <geom name="left_finger" class="finger" pos="0 0.008 0"/>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="right_finger" body2="left_finger"/>
  </contact>

  <actuator>
    <position name="right_finger" class="finger" joint="right_finger"/>
    <position name="left_finger" class="finger" joint="left_finger"/>
  </actuator>

  <sensor>
    <framepos name="grip_pos" objtype="site" objname="grip"/>
    <framelinvel name="grip_linvel" objtype="site" objname="grip"/>
    <jointpos name="right_finger_pos" joint="right_finger"/>
    <jointpos name="left_finger_pos" joint="left_finger"/>
    <jointvel name="right_finger_vel" joint="right_finger"/>
    <jointvel name="left_finger_vel" joint="left_finger"/>
  </sensor>
</mujoco>
