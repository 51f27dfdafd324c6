<!-- Hitbot Z-Arm S622, 6-DoF arm (robot only). Built for zarm-envs; no vendor CAD or URDF was used.

     Kinematics: UR-type 6R in standard DH (d1 0.140, a2 -0.280, a3 -0.240, d4 0.102, d5 0.102, d6 0.100;
     alpha pi/2, 0, 0, pi/2, -pi/2, 0). Each link body is the DH frame of the joint that moves it, so every
     hinge turns about its body's z axis and each child sits at (a, 0, d) turned by Rx(alpha).
     The world frame of this file is the controller's base frame: poses map 1:1 to MoveL.
     At q = 0 the arm is stretched along -x; `home` is q = (0, -90, 90, -90, -90, 0) deg, with the
     flange at (-0.342, -0.102, 0.320) m and the tool axis pointing down.
     Meshes and inertials: scripts/generate_zarm_s622_assets.py. Sources and status: README.md. -->
<mujoco model="zarm_s622">
  <compiler angle="radian" meshdir="assets" autolimits="true"/>

  <default>
    <default class="zarm_s622">
      <material specular="0.5" shininess="0.25"/>
      <joint axis="0 0 1"/>
      <!-- Stiff joint servos, as on a position-controlled arm: a position actuator (kp) and a velocity
           actuator (kv) per joint, commanded with the target position and the target velocity
           (PD with velocity feed-forward; the velocity actuators need their own default classes,
           since MuJoCo keeps one actuator default per class). kv is near-critical for the armature plus the link inertia.
           A joint damper would do the same at rest, but it brakes every commanded motion, and MuJoCo's
           constraint solver then sees a braking arm and lets fast contacts pass (see README). -->
      <default class="size_large">
        <joint armature="0.2" damping="1"/>
        <position kp="40000"/>
        <default class="size_large_velocity">
          <velocity kv="300"/>
        </default>
      </default>
      <default class="size_small">
        <joint armature="0.05" damping="0.2"/>
        <position kp="8000"/>
        <default class="size_small_velocity">
          <velocity kv="45"/>
        </default>
      </default>
      <default class="visual">
        <geom type="mesh" contype="0" conaffinity="0" group="2"/>
      </default>
      <default class="collision">
        <geom type="capsule" group="3" rgba="0.5 0.5 0.5 0.3"/>
      </default>
      <site size="0.005" rgba="1 0 0 1" group="4"/>
    </default>
  </default>

  <asset>
    <material class="zarm_s622" name="white" rgba="0.92 0.92 0.90 1"/>
    <material class="zarm_s622" name="grey" rgba="0.35 0.36 0.38 1"/>
    <material class="zarm_s622" name="black" rgba="0.08 0.08 0.09 1"/>
    <mesh file="base.stl"/>
    <mesh file="shoulder.stl"/>
    <mesh file="upper_arm.stl"/>
    <mesh file="forearm.stl"/>
    <mesh file="wrist1.stl"/>
    <mesh file="wrist2.stl"/>
    <mesh file="wrist3.stl"/>
  </asset>

  <worldbody>
    <body name="base" childclass="zarm_s622">
      <inertial pos="0 0 0.035645" mass="0.78" fullinertia="0.0013144 0.0013144 0.001781 0 0 0"/>
      <geom class="visual" mesh="base" material="grey"/>
      <geom name="base_collision" class="collision" type="cylinder" size="0.075 0.035" pos="0 0 0.035"/>
      <body name="shoulder" gravcomp="1">
        <inertial pos="0 0 0.13649" mass="2.12" fullinertia="0.0045731 0.0041768 0.004501 0 0 0"/>
        <joint name="joint1" class="size_large" range="-3.0543 3.0543"/>
        <geom class="visual" mesh="shoulder" material="white"/>
        <geom name="shoulder_collision" class="collision" size="0.06 0.03" pos="0 0 0.14" quat="1 1 0 0"/>
        <body name="upper_arm" pos="0 0 0.14" quat="1 1 0 0" gravcomp="1">
          <inertial pos="-0.1406 0 0.088103" mass="4.81" fullinertia="0.005274 0.057971 0.058304 0 -0.0013231 0"/>
          <joint name="joint2" class="size_large" range="-4.6251 1.4835"/>
          <geom class="visual" mesh="upper_arm" material="white"/>
          <geom name="upper_arm_collision" class="collision" size="0.048 0.14" pos="-0.14 0 0.09" quat="1 0 1 0"/>
          <body name="forearm" pos="-0.28 0 0" gravcomp="1">
            <inertial pos="-0.12397 0 0.015" mass="2.23" fullinertia="0.0013246 0.017893 0.018001 0 0 0"/>
            <joint name="joint3" class="size_large" range="-2.8274 2.8274"/>
            <geom class="visual" mesh="forearm" material="white"/>
            <geom name="forearm_collision" class="collision" size="0.038 0.105" pos="-0.135 0 0.015" quat="1 0 1 0"/>
            <body name="wrist1" pos="-0.24 0 0" gravcomp="1">
              <inertial pos="0 0 0.090791" mass="1.6" fullinertia="0.0021289 0.001841 0.0016375 0 0 0"/>
              <joint name="joint4" class="size_small" range="-4.6251 1.4835"/>
              <geom class="visual" mesh="wrist1" material="grey"/>
              <geom name="wrist1_collision" class="collision" size="0.042 0.03" pos="0 0 0.102" quat="1 1 0 0"/>
              <body name="wrist2" pos="0 0 0.102" quat="1 1 0 0" gravcomp="1">
                <inertial pos="0 0 0.092926" mass="1.6" fullinertia="0.0020224 0.0017218 0.0016535 0 0 0"/>
                <joint name="joint5" class="size_small" range="-3.0543 3.0543"/>
                <geom class="visual" mesh="wrist2" material="grey"/>
                <geom name="wrist2_collision" class="collision" size="0.042 0.03" pos="0 0 0.102" quat="1 1 0 0"/>
                <body name="wrist3" pos="0 0 0.102" quat="1 -1 0 0" gravcomp="1">
                  <inertial pos="0 0 0.071043" mass="0.54" fullinertia="0.00031189 0.00031189 0.00037009 0 0 0"/>
                  <joint name="joint6" class="size_small" range="-3.0543 3.0543"/>
                  <geom class="visual" mesh="wrist3" material="black"/>
                  <geom name="wrist3_collision" class="collision" size="0.038 0.022" pos="0 0 0.066"/>
                  <site name="attachment_site" pos="0 0 0.1"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position class="size_large" name="actuator1" joint="joint1" ctrlrange="-3.0543 3.0543"/>
    <position class="size_large" name="actuator2" joint="joint2" ctrlrange="-4.6251 1.4835"/>
    <position class="size_large" name="actuator3" joint="joint3" ctrlrange="-2.8274 2.8274"/>
    <position class="size_small" name="actuator4" joint="joint4" ctrlrange="-4.6251 1.4835"/>
    <position class="size_small" name="actuator5" joint="joint5" ctrlrange="-3.0543 3.0543"/>
    <position class="size_small" name="actuator6" joint="joint6" ctrlrange="-3.0543 3.0543"/>
    <velocity class="size_large_velocity" name="velocity1" joint="joint1"/>
    <velocity class="size_large_velocity" name="velocity2" joint="joint2"/>
    <velocity class="size_large_velocity" name="velocity3" joint="joint3"/>
    <velocity class="size_small_velocity" name="velocity4" joint="joint4"/>
    <velocity class="size_small_velocity" name="velocity5" joint="joint5"/>
    <velocity class="size_small_velocity" name="velocity6" joint="joint6"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="0 -1.5708 1.5708 -1.5708 -1.5708 0" ctrl="0 -1.5708 1.5708 -1.5708 -1.5708 0 0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
