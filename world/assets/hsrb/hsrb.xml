<!--
  Toyota Human Support Robot HSR-B (hsrb4s), written for Lucy from the numbers in
  shared/hsr/hsrb_kinematics.yaml (sources: shared/hsr/SOURCES.md). No mesh and no
  URDF text was copied: every collision and visual shape is a primitive sized from the
  bounding boxes measured on the official collision meshes.

  Frames follow the URDF: each body's pos/quat is the child frame in its parent at joint
  position 0, and each joint axis is in the child frame. Quaternions are w x y z.

  Deliberate simplifications (see docs/world.md):
    * the base is holonomic: slide odom_x, slide odom_y, hinge odom_t in the world; the
      wheels and casters are not simulated (base_roll_link is welded to base_link);
    * torso_lift_joint follows arm_lift_joint at 0.5 through an equality constraint;
    * hand_motor_joint drives both proximal finger joints through equality constraints;
      each distal joint follows its own proximal joint (-1, offset -0.087) so the pads
      keep a constant -5 deg angle; the passive spring joints are locked at 0;
    * arm_flex_link ixx 7.528 (a typo in every source) is 0.007528; hand_l_distal_link
      ixz (equal to its iyy in the source, not a physical tensor) is 0; base_link has its
      real 11.018 kg with the 50 kg dummy's inertia scaled by 11.018/50; hand_palm_link
      inertia is the palm box's.

  Actuators: velocity servos (intvelocity: the command integrates into a set point that
  a PD servo tracks) on the base, arm and head joints, and a position servo with a
  limited torque on hand_motor_joint. The gains here are standalone defaults; a scene
  built by world.scene takes them from configs/robots/hsrb.yaml.

  Collision bits (contype / conaffinity): environment and objects 1/1; robot body links
  2/9; arm links 10/1; fingers 14/5. So the robot touches the environment and objects,
  the arm and hand touch the robot's body (base, torso, head, shoulder), the two fingers
  touch each other, and no two arm links (adjacent or not) touch each other.
-->
<mujoco model="hsrb">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10"/>

  <default>
    <default class="hsrb">
      <joint damping="1.0" armature="0.01"/>
      <geom contype="2" conaffinity="9" condim="3" friction="0.8 0.005 0.0001"
            solref="0.004 1" solimp="0.95 0.99 0.001 0.5 2" rgba="0.92 0.92 0.92 1"/>
      <site group="4" size="0.005"/>
      <default class="body_link">
        <geom contype="2" conaffinity="9"/>
      </default>
      <default class="dark">
        <geom rgba="0.2 0.2 0.22 1"/>
      </default>
      <default class="arm_link">
        <geom contype="10" conaffinity="1"/>
      </default>
      <default class="finger">
        <joint damping="0.05" armature="0.0005"/>
        <geom contype="14" conaffinity="5" rgba="0.25 0.25 0.28 1"/>
        <default class="finger_pad">
          <geom condim="4" friction="1.0 0.01 0.0001" rgba="0.1 0.1 0.1 1"/>
        </default>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base_link" childclass="hsrb">
      <joint name="odom_x" type="slide" axis="1 0 0" damping="0" armature="0"/>
      <joint name="odom_y" type="slide" axis="0 1 0" damping="0" armature="0"/>
      <joint name="odom_t" type="hinge" axis="0 0 1" damping="0" armature="0"/>
      <inertial pos="-0.025978 -0.005498 0.17633" mass="11.017971"
                fullinertia="0.082458495 0.075715497 0.033252236 0.000095674 0.006804699 0.00391138"/>
      <geom name="base_disc" class="body_link" type="cylinder" size="0.2186 0.0652" pos="0 0 0.0768"/>
      <geom name="base_column" class="body_link" type="box" size="0.1125 0.1855 0.2815" pos="-0.0745 0.0015 0.4235"/>
      <geom name="base_laser_housing" class="dark" type="box" size="0.0745 0.0485 0.0385" pos="0.1345 0.0005 0.1805"/>
      <site name="base_range_sensor_link" pos="0.1675 0 0.1844"/>
      <site name="base_imu_frame" pos="0.0005 0.1296 0.181"/>

      <body name="base_roll_link">
        <inertial pos="-0.019482 0.002191 0.071013" mass="10.239419"
                  fullinertia="0.07671 0.09057 0.145 -0.01005 0.001749 0.001549"/>
      </body>

      <body name="torso_lift_link" pos="0 0 0.752" gravcomp="1">
        <joint name="torso_lift_joint" type="slide" axis="0 0 1" range="0 0.345"/>
        <inertial pos="-0.051142 0.003454 -0.2905" mass="3.420779"
                  fullinertia="0.1045 0.105 0.01284 -0.000460884801 0.000101130383 0.002941"/>
        <geom name="torso_column" class="body_link" type="box" size="0.07695 0.069 0.27715" pos="-0.03845 0 -0.31635"/>

        <body name="head_pan_link" gravcomp="1">
          <joint name="head_pan_joint" axis="0 0 1" range="-3.84 1.75"/>
          <inertial pos="0.001724 -0.001969 -0.028886" mass="0.571903"
                    fullinertia="0.0009711421 0.00065335493 0.000765202576 0.00006179487 -0.000113923121 0.000069036305"/>
          <geom name="head_pan_housing" class="dark" type="box" size="0.0524 0.06155 0.03765" pos="-0.0071 0 -0.01235"/>

          <body name="head_tilt_link" pos="0.02 0 0" gravcomp="1">
            <joint name="head_tilt_joint" axis="0 -1 0" range="-1.57 0.52" damping="10.0"/>
            <inertial pos="-0.055376 -0.002436 0.117733" mass="2.123802"
                      fullinertia="0.01941 0.01498 0.01167 -0.000138091054 0.005035 0.000087492537"/>
            <geom name="head_face" class="body_link" type="box" size="0.09715 0.1089 0.073" pos="-0.05285 0.0008 0.047"/>
            <geom name="head_display" class="dark" type="box" size="0.0189 0.1 0.0575" pos="-0.0761 0 0.1465"/>
            <site name="head_center_camera_frame" pos="0.0195 0 0.061" quat="0.5 -0.5 0.5 -0.5"/>
            <site name="head_l_stereo_camera_link" pos="0.02 0.07 0.061" quat="0.5 -0.5 0.5 -0.5"/>
            <site name="head_r_stereo_camera_link" pos="0.02 -0.07 0.061" quat="0.5 -0.5 0.5 -0.5"/>

            <!-- head_rgbd_sensor_link IS the optical frame: z forward, x right, y down. -->
            <body name="head_rgbd_sensor_link" pos="-0.079796 0.022 0.215172" quat="0.5 -0.5 0.5 -0.5">
              <inertial pos="0 0 -0.015" mass="0.01" diaginertia="0.00001 0.00001 0.00001"/>
              <geom name="head_xtion" class="dark" type="box" size="0.0904 0.02125 0.01565" pos="0.0222 0.00875 -0.01765"/>
              <!-- MuJoCo cameras look along -z with +y up: a half turn about x. fovy = 2 atan(240 / 554.3827). -->
              <camera name="head_rgbd_sensor" quat="0 1 0 0" fovy="46.816918396317014" resolution="640 480"/>
            </body>
          </body>
        </body>
      </body>

      <body name="arm_lift_link" pos="0 0 0.34" gravcomp="1">
        <joint name="arm_lift_joint" type="slide" axis="0 0 1" range="0 0.69" actuatorgravcomp="true"
               actuatorfrcrange="-300 300"/>
        <inertial pos="0.051549 0.042438 -0.064145" mass="1.275819"
                  fullinertia="0.004633 0.008065 0.007672 0.000475272668 -0.002403 -0.000100268629"/>
        <geom name="arm_lift_shoulder" class="body_link" type="box" size="0.0651 0.109 0.08815" pos="0.1122 0.0342 -0.05155"/>

        <body name="arm_flex_link" pos="0.141 0.078 0" gravcomp="1">
          <joint name="arm_flex_joint" axis="0 -1 0" range="-2.62 0" actuatorgravcomp="true"
                 actuatorfrcrange="-100 100"/>
          <inertial pos="0.000632 0.006404 0.118529" mass="1.339295"
                    fullinertia="0.007528 0.007102 0.001552 -0.000020284207 -0.000022947194 -0.000091796075"/>
          <geom name="arm_flex_upper_arm" class="arm_link" type="box" size="0.0381 0.0573 0.13625" pos="-0.0007 0.0082 0.09975"/>

          <body name="arm_roll_link" pos="0.005 0 0.345" gravcomp="1">
            <joint name="arm_roll_joint" axis="0 0 1" range="-2.09 3.84" damping="0.1" actuatorgravcomp="true"
                   actuatorfrcrange="-100 100"/>
            <inertial pos="-0.006927 0.002039 -0.064837" mass="0.247936"
                      fullinertia="0.004267 0.000780923828 0.00412 -0.000018322199 0.000017984455 -0.00001392334"/>
            <geom name="arm_roll_forearm" class="arm_link" type="box" size="0.03785 0.05435 0.068" pos="-0.00575 0.00545 -0.04"/>

            <body name="wrist_flex_link" gravcomp="1">
              <joint name="wrist_flex_joint" axis="0 -1 0" range="-1.92 1.22" armature="0.02"
                     actuatorgravcomp="true" actuatorfrcrange="-100 100"/>
              <inertial pos="0.000131 -0.003929 0.00217" mass="0.681225"
                        fullinertia="0.000074353558 0.000038432887 0.000064680918 0.000000494515 0.000000022937 -0.00000255576"/>
              <geom name="wrist_flex_joint_housing" class="arm_link" type="cylinder" size="0.017 0.02" pos="0 0 0.03"/>

              <body name="wrist_roll_link" gravcomp="1">
                <joint name="wrist_roll_joint" axis="0 0 1" range="-1.92 3.67" actuatorgravcomp="true"
                       actuatorfrcrange="-100 100"/>
                <inertial pos="-0.001416 -0.001547 0.081689" mass="0.761692"
                          fullinertia="0.000805633819 0.000768077165 0.000453406611 -0.000014431758 0.000028204659 0.000022460226"/>
                <geom name="wrist_roll_housing" class="arm_link" type="box" size="0.0394 0.0505 0.04605" pos="-0.0079 0 0.09415"/>
                <!-- 6-axis force-torque sensor frame: z points back towards the arm. -->
                <site name="wrist_ft_sensor_frame" pos="0 0 0.0735" quat="0 1 0 0"/>

                <body name="hand_palm_link" pos="0.012 0 0.1405" quat="0 0 0 1" gravcomp="1">
                  <inertial pos="0 0 0" mass="0.15" diaginertia="0.0000738 0.0000455445 0.0000617445"/>
                  <geom name="hand_palm" class="arm_link" type="box" size="0.0183 0.03 0.02395" pos="0.0001 0 -0.02395"/>
                  <!-- Grasp point (TCP): the middle of the distal pads, 0.065 m out of the palm. -->
                  <site name="grasp_point" pos="0 0 0.065" group="3" rgba="1 0 0 1"/>
                  <site name="hand_camera_frame" pos="0.039 0 -0.0045"/>

                  <body name="hand_motor_dummy_link" gravcomp="1">
                    <joint name="hand_motor_joint" axis="1 0 0" range="-0.798 1.24" damping="0.0001" armature="0.001"/>
                    <inertial pos="0 0 0" mass="0.001" diaginertia="0.000001 0.000001 0.000001"/>
                  </body>

                  <body name="hand_l_proximal_link" pos="-0.01675 -0.0245 -0.0175" childclass="finger" gravcomp="1">
                    <joint name="hand_l_proximal_joint" axis="1 0 0" range="-0.798 1.24"/>
                    <body name="hand_l_spring_proximal_link" gravcomp="1">
                      <inertial pos="0.021418 0.00248 0.022688" mass="0.043589"
                                fullinertia="0.000026033886 0.000028824811 0.000005135919 -0.000000144078 -0.00000198241 -0.000001268421"/>
                      <geom name="hand_l_proximal_phalanx" type="box" size="0.0181 0.007875 0.02" pos="0.0169 -0.004125 0.035"/>
                      <body name="hand_l_mimic_distal_link" pos="0 0 0.07" gravcomp="1">
                        <body name="hand_l_distal_link" gravcomp="1">
                          <joint name="hand_l_distal_joint" axis="1 0 0" range="-1.33 0.72"/>
                          <inertial pos="0.011116 0.005679 0.017532" mass="0.027731"
                                    fullinertia="0.000004451952 0.000000503765 0.000004456764 -0.000000617574 0 -0.000000435048"/>
                          <geom name="hand_l_distal_phalanx" type="box" size="0.02 0.0115 0.02" pos="0.02 0.0015 0.02"/>
                          <geom name="hand_l_finger_pad" class="finger_pad" type="box" size="0.02 0.005 0.016" pos="0.02 0.0152 0.025" quat="0.99905397 0.04348628 0 0"/>
                          <site name="hand_l_finger_tip_frame" pos="0.01675 0.01865 0.04289" quat="0.70710678118654757 -0.70710678118654757 0 0"/>
                          <site name="hand_l_finger_vacuum_frame" pos="0.00475 -0.011539 0.03322" quat="0.92387953251128674 0.38268343236508978 0 0"/>
                        </body>
                      </body>
                    </body>
                  </body>

                  <body name="hand_r_proximal_link" pos="-0.01675 0.0245 -0.0175" childclass="finger" gravcomp="1">
                    <joint name="hand_r_proximal_joint" axis="-1 0 0" range="-0.798 1.24"/>
                    <body name="hand_r_spring_proximal_link" gravcomp="1">
                      <inertial pos="0.013203 0.002096 0.023311" mass="0.043956"
                                fullinertia="0.00002623664 0.000028838232 0.000004957151 0.00000001631 0.000001281845 -0.000001621709"/>
                      <geom name="hand_r_proximal_phalanx" type="box" size="0.0181 0.007875 0.02" pos="0.0169 0.004125 0.035"/>
                      <body name="hand_r_mimic_distal_link" pos="0 0 0.07" gravcomp="1">
                        <body name="hand_r_distal_link" gravcomp="1">
                          <joint name="hand_r_distal_joint" axis="-1 0 0" range="-1.33 0.72"/>
                          <inertial pos="0.014256 -0.008321 0.015591" mass="0.020927"
                                    fullinertia="0.00000307518 0.000004074079 0.000002807795 -0.00000004954 0.000000009481 0.000000843648"/>
                          <geom name="hand_r_distal_phalanx" type="box" size="0.02 0.0115 0.02" pos="0.02 -0.0015 0.02"/>
                          <geom name="hand_r_finger_pad" class="finger_pad" type="box" size="0.02 0.005 0.016" pos="0.02 -0.0152 0.025" quat="0.99905397 -0.04348628 0 0"/>
                          <site name="hand_r_finger_tip_frame" pos="0.01675 -0.01865 0.04289" quat="0.70710678118654757 0.70710678118654757 0 0"/>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <equality>
    <joint name="torso_follows_lift" joint1="torso_lift_joint" joint2="arm_lift_joint" polycoef="0 0.5 0 0 0"
           solref="0.004 1" solimp="0.99 0.999 0.001 0.5 2"/>
    <joint name="hand_l_proximal_follows_motor" joint1="hand_l_proximal_joint" joint2="hand_motor_joint"
           polycoef="0 1 0 0 0" solref="0.004 1" solimp="0.99 0.999 0.001 0.5 2"/>
    <joint name="hand_r_proximal_follows_motor" joint1="hand_r_proximal_joint" joint2="hand_motor_joint"
           polycoef="0 1 0 0 0" solref="0.004 1" solimp="0.99 0.999 0.001 0.5 2"/>
    <joint name="hand_l_distal_keeps_pad_angle" joint1="hand_l_distal_joint" joint2="hand_l_proximal_joint"
           polycoef="-0.087 -1 0 0 0" solref="0.004 1" solimp="0.99 0.999 0.001 0.5 2"/>
    <joint name="hand_r_distal_keeps_pad_angle" joint1="hand_r_distal_joint" joint2="hand_r_proximal_joint"
           polycoef="-0.087 -1 0 0 0" solref="0.004 1" solimp="0.99 0.999 0.001 0.5 2"/>
  </equality>

  <actuator>
    <intvelocity name="odom_x" joint="odom_x" kp="50000" kv="2600" actrange="-1000 1000" forcerange="-500 500"/>
    <intvelocity name="odom_y" joint="odom_y" kp="50000" kv="2600" actrange="-1000 1000" forcerange="-500 500"/>
    <intvelocity name="odom_t" joint="odom_t" kp="1600" kv="80" actrange="-1000 1000" forcerange="-100 100"/>
    <intvelocity name="arm_lift_joint" joint="arm_lift_joint" kp="20000" kv="700" actrange="0 0.69"/>
    <intvelocity name="arm_flex_joint" joint="arm_flex_joint" kp="1000" kv="37" actrange="-2.62 0"/>
    <intvelocity name="arm_roll_joint" joint="arm_roll_joint" kp="200" kv="5" actrange="-2.09 3.84"/>
    <intvelocity name="wrist_flex_joint" joint="wrist_flex_joint" kp="200" kv="5" actrange="-1.92 1.22"/>
    <intvelocity name="wrist_roll_joint" joint="wrist_roll_joint" kp="100" kv="2.2" actrange="-1.92 3.67"/>
    <intvelocity name="head_pan_joint" joint="head_pan_joint" kp="100" kv="4" actrange="-3.84 1.75" forcerange="-100 100"/>
    <intvelocity name="head_tilt_joint" joint="head_tilt_joint" kp="100" kv="4" actrange="-1.57 0.52" forcerange="-100 100"/>
    <position name="hand_motor_joint" joint="hand_motor_joint" kp="20" kv="0.3" ctrlrange="-0.798 1.24" forcerange="-8 8"/>
  </actuator>

  <sensor>
    <force name="wrist_ft_force" site="wrist_ft_sensor_frame"/>
    <torque name="wrist_ft_torque" site="wrist_ft_sensor_frame"/>
  </sensor>
</mujoco>
