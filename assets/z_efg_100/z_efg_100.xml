<!-- Electric parallel gripper after the Hitbot Z-EFG-100, modelled from primitives (no vendor CAD).

     Frame: the mounting face, z along the tool axis (away from the flange). The fingers slide along
     +-y, 0..50 mm each (stroke 0..100 mm). The TCP site `tcp` is 0.22 m from the mounting face, between
     the fingers 15 mm above their tips. Mass 0.88 kg (housing 0.70, fingers 0.09 each). The fingers are coupled
     (one motor, as the real gripper) and hold with up to 400 N (its lead screw does not back-drive); rubber pads, friction 2. Grip force,
     finger speed and pad friction are assumed values; see README.md. -->
<mujoco model="z_efg_100">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="z_efg_100">
      <geom rgba="0.20 0.20 0.22 1"/>
      <default class="finger">
        <joint type="slide" range="0 0.05" armature="0.5" damping="40"/>
        <geom type="box" size="0.012 0.006 0.0525" condim="4" friction="2 0.05 0.001" solref="0.005 1"
              solimp="0.95 0.99 0.001" rgba="0.10 0.10 0.11 1"/>
        <position kp="20000" ctrlrange="0 0.05" forcerange="-400 400"/>
      </default>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2"/>
      </default>
      <site size="0.005" rgba="1 0 0 1" group="4"/>
    </default>
  </default>

  <worldbody>
    <body name="gripper" childclass="z_efg_100" gravcomp="1">
      <inertial pos="0 0 0.06" mass="0.7" diaginertia="0.0012 0.0009 0.0007"/>
      <geom name="housing" type="box" pos="0 0 0.065" size="0.032 0.05 0.065"/>
      <geom class="visual" type="cylinder" pos="0 0 0.006" size="0.04 0.006" rgba="0.55 0.56 0.58 1"/>
      <geom class="visual" type="box" pos="0 0 0.127" size="0.02 0.056 0.003" rgba="0.85 0.45 0.10 1"/>
      <site name="tcp" pos="0 0 0.22"/>
      <body name="right_finger" pos="0 0 0.13" gravcomp="1">
        <inertial pos="0 0.006 0.0525" mass="0.09" diaginertia="1e-4 1e-4 1e-5"/>
        <joint name="right_finger" class="finger" axis="0 1 0"/>
        <geom name="right_finger" class="finger" pos="0 0.006 0.0525"/>
      </body>
      <body name="left_finger" pos="0 0 0.13" gravcomp="1">
        <inertial pos="0 -0.006 0.0525" mass="0.09" diaginertia="1e-4 1e-4 1e-5"/>
        <joint name="left_finger" class="finger" axis="0 -1 0"/>
        <geom name="left_finger" class="finger" pos="0 -0.006 0.0525"/>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="right_finger" body2="left_finger"/>
  </contact>

  <!-- One motor drives both fingers through a rack and pinion: the left finger mirrors the right. -->
  <equality>
    <joint name="finger_coupling" joint1="left_finger" joint2="right_finger" polycoef="0 1 0 0 0"
           solref="0.005 1"/>
  </equality>

  <actuator>
    <position name="fingers" class="finger" joint="right_finger"/>
  </actuator>

  <sensor>
    <framepos name="grip_pos" objtype="site" objname="tcp"/>
    <framelinvel name="grip_linvel" objtype="site" objname="tcp"/>
    <jointpos name="right_finger_pos" joint="right_finger"/>
    <jointpos name="left_finger_pos" joint="left_finger"/>
    <jointvel name="right_finger_vel" joint="right_finger"/>
    <jointvel name="left_finger_vel" joint="left_finger"/>
  </sensor>
</mujoco>
