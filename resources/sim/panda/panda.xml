<!--
  Franka Emika Panda (7 DOF arm + parallel hand) for pats::sim, MuJoCo 2.2.2 MJCF.

  Derived work, see NOTICE.md beside this file:
  - kinematics and mesh references: MuJoCo's own URDF import of moveit_resources panda.urdf
    (visual tags dropped, compiler meshdir pointed at the collision STLs) saved with mj_saveLastXML;
    Apache-2.0, LICENSE.moveit_resources_panda_description.
  - inertial parameters: franka_ros franka_description/robots/common/inertial.yaml (identified
    values by Gaz et al.), finger pad boxes: franka_hand.xacro; Apache-2.0, LICENSE.franka_ros.
  - joint ranges: Franka's official limits (franka_ros joint_limits.yaml).
  - added for pats: position actuators, joint damping/armature, finger equality and width
    tendon, finger pads, the TCP site, colours. Meshes in meshes/ are the collision STLs, copied
    unchanged.

  Included by the scene files in resources/sim/, whose <compiler meshdir> is relative to them.
  Frames: panda_link0 is the robot's `base` frame. The `tcp` site sits 0.1034 m along panda_hand z.
-->
<mujoco model="panda">
  <!-- MuJoCo's contacts are soft: under a steady load along the pads (an object hanging in the
       hand) the friction gives way slowly, a few mm/s, where rubber pads squeezed at 40 N hold
       still. The no-slip pass after the main solver removes that creep (scenes keep their other
       options; this element only adds to them). Measured in tests/sim/grasp_test.cpp. -->
  <option noslip_iterations="10"/>
  <default>
    <default class="panda">
      <geom contype="1" conaffinity="1" condim="4" material="panda_white"/>
      <joint limited="true" armature="0.1" damping="40"/>
      <position ctrllimited="true" forcelimited="true"/>
      <default class="panda_wrist">
        <joint armature="0.05" damping="8"/>
      </default>
      <default class="panda_finger">
        <joint armature="0.01" damping="2" limited="true"/>
      </default>
      <default class="panda_pad">
        <geom type="box" condim="4" friction="1.5 0.02 0.0002" solref="0.004 1" solimp="0.95 0.99 0.001"
              material="panda_dark" priority="1"/>
      </default>
      <default class="panda_finger_hull">
        <geom group="3" contype="1" conaffinity="1" type="box" material="panda_dark"/>
      </default>
    </default>
  </default>

  <asset>
    <mesh name="link0" file="link0.stl"/>
    <mesh name="link1" file="link1.stl"/>
    <mesh name="link2" file="link2.stl"/>
    <mesh name="link3" file="link3.stl"/>
    <mesh name="link4" file="link4.stl"/>
    <mesh name="link5" file="link5.stl"/>
    <mesh name="link6" file="link6.stl"/>
    <mesh name="link7" file="link7.stl"/>
    <mesh name="hand" file="hand.stl"/>
    <mesh name="finger" file="finger.stl"/>
    <material name="panda_white" rgba="0.93 0.93 0.95 1" specular="0.4" shininess="0.4"/>
    <material name="panda_dark" rgba="0.18 0.18 0.2 1" specular="0.2"/>
  </asset>

  <worldbody>
    <body name="panda_link0" pos="0 0 0" childclass="panda">
      <inertial pos="-0.041018 -0.00014 0.049974" mass="0.629769"
                fullinertia="0.00315 0.00388 0.004285 8.2904e-07 0.00015 8.2299e-06"/>
      <geom type="mesh" mesh="link0"/>
      <body name="panda_link1" pos="0 0 0.333">
        <inertial pos="0.003875 0.002081 -0.04762" mass="4.970684"
                  fullinertia="0.70337 0.70661 0.009117 -0.000139 0.006772 0.019169"/>
        <joint name="panda_joint1" axis="0 0 1" range="-2.8973 2.8973"/>
        <geom type="mesh" mesh="link1"/>
        <body name="panda_link2" quat="0.707107 -0.707107 0 0">
          <inertial pos="-0.003141 -0.02872 0.003495" mass="0.646926"
                    fullinertia="0.007962 0.02811 0.025995 -0.003925 0.010254 0.000704"/>
          <joint name="panda_joint2" axis="0 0 1" range="-1.7628 1.7628"/>
          <geom type="mesh" mesh="link2"/>
          <body name="panda_link3" pos="0 -0.316 0" quat="0.707107 0.707107 0 0">
            <inertial pos="0.027518 0.039252 -0.066502" mass="3.228604"
                      fullinertia="0.037242 0.036155 0.01083 -0.004761 -0.011396 -0.012805"/>
            <joint name="panda_joint3" axis="0 0 1" range="-2.8973 2.8973"/>
            <geom type="mesh" mesh="link3"/>
            <body name="panda_link4" pos="0.0825 0 0" quat="0.707107 0.707107 0 0">
              <inertial pos="-0.05317 0.104419 0.027454" mass="3.587895"
                        fullinertia="0.025853 0.019552 0.028323 0.007796 -0.001332 0.008641"/>
              <joint name="panda_joint4" axis="0 0 1" range="-3.0718 -0.0698"/>
              <geom type="mesh" mesh="link4"/>
              <body name="panda_link5" pos="-0.0825 0.384 0" quat="0.707107 -0.707107 0 0">
                <inertial pos="-0.011953 0.041065 -0.038437" mass="1.225946"
                          fullinertia="0.035549 0.029474 0.008627 -0.002117 -0.004037 0.000229"/>
                <joint name="panda_joint5" class="panda_wrist" axis="0 0 1" range="-2.8973 2.8973"/>
                <geom type="mesh" mesh="link5"/>
                <body name="panda_link6" quat="0.707107 0.707107 0 0">
                  <inertial pos="0.060149 -0.014117 -0.010517" mass="1.666555"
                            fullinertia="0.001964 0.004354 0.005433 0.000109 -0.001158 0.000341"/>
                  <joint name="panda_joint6" class="panda_wrist" axis="0 0 1" range="-0.0175 3.7525"/>
                  <geom type="mesh" mesh="link6"/>
                  <body name="panda_link7" pos="0.088 0 0" quat="0.707107 0.707107 0 0">
                    <inertial pos="0.010517 -0.004252 0.061597" mass="0.735522"
                              fullinertia="0.012516 0.010027 0.004815 -0.000428 -0.001196 -0.000741"/>
                    <joint name="panda_joint7" class="panda_wrist" axis="0 0 1" range="-2.8973 2.8973"/>
                    <geom type="mesh" mesh="link7"/>
                    <body name="panda_hand" pos="0 0 0.107" quat="0.92388 0 0 -0.382683">
                      <inertial pos="-0.01 0 0.03" mass="0.73" diaginertia="0.001 0.0025 0.0017"/>
                      <geom type="mesh" mesh="hand" material="panda_dark"/>
                      <site name="tcp" pos="0 0 0.1034" size="0.005" rgba="1 0 0 0" group="4"/>
                      <body name="panda_leftfinger" pos="0 0 0.0584">
                        <inertial pos="0 0 0" mass="0.015" diaginertia="2.375e-06 2.375e-06 7.5e-07"/>
                        <joint name="panda_finger_joint1" class="panda_finger" axis="0 1 0" type="slide" range="0 0.04"/>
                        <geom type="mesh" mesh="finger" contype="0" conaffinity="0" material="panda_dark"/>
                        <geom class="panda_finger_hull" pos="0 0.0185 0.011" size="0.011 0.0075 0.01"/>
                        <geom class="panda_finger_hull" pos="0 0.0159 0.02835" euler="0.5236 0 0" size="0.00875 0.0035 0.01175"/>
                        <geom name="left_pad" class="panda_pad" pos="0 0.00758 0.04525" size="0.00875 0.0076 0.00925"/>
                      </body>
                      <body name="panda_rightfinger" pos="0 0 0.0584">
                        <inertial pos="0 0 0" mass="0.015" diaginertia="2.375e-06 2.375e-06 7.5e-07"/>
                        <joint name="panda_finger_joint2" class="panda_finger" axis="0 -1 0" type="slide" range="0 0.04"/>
                        <geom quat="0 0 0 1" type="mesh" mesh="finger" contype="0" conaffinity="0" material="panda_dark"/>
                        <geom class="panda_finger_hull" pos="0 -0.0185 0.011" size="0.011 0.0075 0.01"/>
                        <geom class="panda_finger_hull" pos="0 -0.0159 0.02835" euler="-0.5236 0 0" size="0.00875 0.0035 0.01175"/>
                        <geom name="right_pad" class="panda_pad" pos="0 -0.00758 0.04525" size="0.00875 0.0076 0.00925"/>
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

  <!-- Links two apart along the chain overlap as convex hulls near the joints (the SRDF marks
       these pairs Adjacent/Never); parent-child pairs are filtered by MuJoCo already. -->
  <contact>
    <exclude body1="panda_link0" body2="panda_link2"/>
    <exclude body1="panda_link1" body2="panda_link3"/>
    <exclude body1="panda_link2" body2="panda_link4"/>
    <exclude body1="panda_link3" body2="panda_link5"/>
    <exclude body1="panda_link4" body2="panda_link6"/>
    <exclude body1="panda_link5" body2="panda_link7"/>
    <exclude body1="panda_link6" body2="panda_hand"/>
    <exclude body1="panda_link7" body2="panda_leftfinger"/>
    <exclude body1="panda_link7" body2="panda_rightfinger"/>
    <exclude body1="panda_leftfinger" body2="panda_rightfinger"/>
  </contact>

  <!-- The hand's fingers are mechanically coupled: they move symmetrically. -->
  <equality>
    <joint name="finger_coupling" joint1="panda_finger_joint1" joint2="panda_finger_joint2"
           polycoef="0 1 0 0 0" solref="0.005 1"/>
  </equality>

  <!-- Opening between the pads (m) = sum of the finger joints. -->
  <tendon>
    <fixed name="finger_width">
      <joint joint="panda_finger_joint1" coef="1"/>
      <joint joint="panda_finger_joint2" coef="1"/>
    </fixed>
  </tendon>

  <!-- Position servos. Forces are the Panda's rated joint torques (87 / 12 N m); the gripper's
       force range is the hand's maximum (the commanded limit is set at run time). -->
  <actuator>
    <position name="panda_joint1" class="panda" joint="panda_joint1" kp="4500" ctrlrange="-2.8973 2.8973" forcerange="-87 87"/>
    <position name="panda_joint2" class="panda" joint="panda_joint2" kp="4500" ctrlrange="-1.7628 1.7628" forcerange="-87 87"/>
    <position name="panda_joint3" class="panda" joint="panda_joint3" kp="3500" ctrlrange="-2.8973 2.8973" forcerange="-87 87"/>
    <position name="panda_joint4" class="panda" joint="panda_joint4" kp="3500" ctrlrange="-3.0718 -0.0698" forcerange="-87 87"/>
    <position name="panda_joint5" class="panda" joint="panda_joint5" kp="1500" ctrlrange="-2.8973 2.8973" forcerange="-12 12"/>
    <position name="panda_joint6" class="panda" joint="panda_joint6" kp="1500" ctrlrange="-0.0175 3.7525" forcerange="-12 12"/>
    <position name="panda_joint7" class="panda" joint="panda_joint7" kp="1000" ctrlrange="-2.8973 2.8973" forcerange="-12 12"/>
    <position name="panda_gripper" class="panda" tendon="finger_width" kp="5000" ctrlrange="0 0.08" forcerange="-140 140"/>
  </actuator>
</mujoco>
