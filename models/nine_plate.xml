<mujoco model="9-plate_mechanism_pattern_0_symmetric_drive">
  <compiler angle="radian"/>

  <option timestep="0.00025" integrator="RK4"/>

  <size nkey="1"/>

  <statistic extent="0.3" center="0 0.0866025 0"/>

  <visual>
    <global offwidth="1280" offheight="960"/>
    <headlight ambient="0.35 0.35 0.35"/>
  </visual>

  <asset>
    <texture type="skybox" colorspace="auto" name="sky" builtin="gradient" rgb1="0.93 0.95 0.98" rgb2="0.55 0.62 0.72" width="256" height="1536"/>
    <material name="card_base" rgba="0.85 0.72 0.52 1"/>
    <material name="card" rgba="0.93 0.89 0.8 1"/>
    <mesh name="plate_mesh_0" vertex="-0.05 -0.0288675 0.001 0.05 -0.0288675 0.001 0 0.057735 0.001 -0.05 -0.0288675 -0.001 0.05 -0.0288675 -0.001 0 0.057735 -0.001" face="0 1 2 3 5 4 0 3 4 0 4 1 1 4 5 1 5 2 2 5 3 2 3 0"/>
    <mesh name="plate_mesh_1" vertex="-0.05 -0.0288675 0.001 0.05 -0.0288675 0.001 0 0.057735 0.001 -0.05 -0.0288675 -0.001 0.05 -0.0288675 -0.001 0 0.057735 -0.001" face="0 1 2 3 5 4 0 3 4 0 4 1 1 4 5 1 5 2 2 5 3 2 3 0"/>
    <mesh name="plate_mesh_2" vertex="-0.0166667 -0.0866025 0.001 0.0333333 0 0.001 -0.0166667 0.0866025 0.001 -0.0166667 -0.0866025 -0.001 0.0333333 0 -0.001 -0.0166667 0.0866025 -0.001" face="0 1 2 3 5 4 0 3 4 0 4 1 1 4 5 1 5 2 2 5 3 2 3 0"/>
    <mesh name="plate_mesh_3" vertex="0.0166667 -0.0866025 0.001 0.0166667 0.0866025 0.001 -0.0333333 0 0.001 0.0166667 -0.0866025 -0.001 0.0166667 0.0866025 -0.001 -0.0333333 0 -0.001" face="0 1 2 3 5 4 0 3 4 0 4 1 1 4 5 1 5 2 2 5 3 2 3 0"/>
  </asset>

  <worldbody>
    <camera name="overview" quat="0.861578 0.464048 0.0975767 0.181166" pos="0.165 -0.258087 0.27"/>
    <camera name="top" pos="0 0.116913 0.57"/>
    <camera name="side" quat="0.545635 0.449758 0.449758 0.545635" pos="0.54 0.116913 0.105"/>
    <light name="sun" castshadow="false" pos="0 0 0.9" dir="0 0.287348 -0.957826" diffuse="0.8 0.8 0.8" type="directional"/>
    <body name="plate_BCJ" pos="0 0.0288675 0">
      <geom name="geom_BCJ" quat="1 0 0 0" type="mesh" density="700" material="card_base" mesh="plate_mesh_0"/>
      <body name="plate_ABI" pos="-0.1 0 0">
        <joint name="pivot_B" range="0 1.0472" ref="1.0472" damping="0.00190449" pos="0.05 -0.0288675 0" limited="true"/>
        <geom name="geom_ABI" quat="1 0 0 0" type="mesh" density="700" material="card_base" mesh="plate_mesh_0"/>
        <body name="plate_BHI" pos="0.0333333 0.057735 0">
          <joint name="crease_B-I" damping="0.00190449" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0"/>
          <geom name="geom_BHI" quat="1 0 0 0" type="mesh" density="700" material="card" mesh="plate_mesh_3"/>
        </body>
      </body>
      <body name="plate_CDE" pos="0.1 0 0">
        <joint name="pivot_C" range="0 1.0472" ref="1.0472" damping="0.00190449" pos="-0.05 -0.0288675 0" axis="0 0 -1" limited="true"/>
        <geom name="geom_CDE" quat="1 0 0 0" type="mesh" density="700" material="card_base" mesh="plate_mesh_1"/>
        <body name="plate_CEF" pos="-0.0333333 0.057735 0">
          <joint name="crease_E-C" damping="0.00190449" pos="0.0333333 0 0" axis="0.5 0.866025 0"/>
          <geom name="geom_CEF" quat="1 0 0 0" type="mesh" density="700" material="card" mesh="plate_mesh_2"/>
        </body>
      </body>
      <body name="plate_BJH" pos="-0.0333333 0.057735 0">
        <joint name="crease_J-B" damping="0.00190449" pos="0.0333333 0 0" axis="0.5 0.866025 0"/>
        <geom name="geom_BJH" quat="1 0 0 0" type="mesh" density="700" material="card" mesh="plate_mesh_2"/>
        <body name="plate_JGH" pos="0.0166667 0.0866025 0">
          <joint name="crease_J-H" damping="0.00190449" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0"/>
          <geom name="geom_JGH" quat="1 0 0 0" type="mesh" density="700" material="card" mesh="plate_mesh_3"/>
        </body>
      </body>
      <body name="plate_CFJ" pos="0.0333333 0.057735 0">
        <joint name="crease_C-J" damping="0.00190449" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0"/>
        <geom name="geom_CFJ" quat="1 0 0 0" type="mesh" density="700" material="card" mesh="plate_mesh_3"/>
        <body name="plate_JFG" pos="-0.0166667 0.0866025 0">
          <joint name="crease_F-J" damping="0.00190449" pos="0.0333333 0 0" axis="0.5 0.866025 0"/>
          <geom name="geom_JFG" quat="1 0 0 0" type="mesh" density="700" material="card" mesh="plate_mesh_2"/>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="plate_BCJ" body2="plate_ABI"/>
    <exclude body1="plate_ABI" body2="plate_BHI"/>
    <exclude body1="plate_ABI" body2="plate_BJH"/>
    <exclude body1="plate_BCJ" body2="plate_CDE"/>
    <exclude body1="plate_BCJ" body2="plate_BHI"/>
    <exclude body1="plate_BCJ" body2="plate_BJH"/>
    <exclude body1="plate_BCJ" body2="plate_CFJ"/>
    <exclude body1="plate_BCJ" body2="plate_CEF"/>
    <exclude body1="plate_BCJ" body2="plate_JGH"/>
    <exclude body1="plate_BCJ" body2="plate_JFG"/>
    <exclude body1="plate_CDE" body2="plate_CFJ"/>
    <exclude body1="plate_CDE" body2="plate_CEF"/>
    <exclude body1="plate_BHI" body2="plate_BJH"/>
    <exclude body1="plate_BHI" body2="plate_JGH"/>
    <exclude body1="plate_BJH" body2="plate_CFJ"/>
    <exclude body1="plate_BJH" body2="plate_JGH"/>
    <exclude body1="plate_BJH" body2="plate_JFG"/>
    <exclude body1="plate_CEF" body2="plate_CFJ"/>
    <exclude body1="plate_JGH" body2="plate_CFJ"/>
    <exclude body1="plate_CFJ" body2="plate_JFG"/>
    <exclude body1="plate_CEF" body2="plate_JFG"/>
    <exclude body1="plate_JGH" body2="plate_JFG"/>
  </contact>

  <equality>
    <connect name="loop_B-H_B" body1="plate_BHI" body2="plate_BJH" anchor="0.0166667 -0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_B-H_H" body1="plate_BHI" body2="plate_BJH" anchor="0.0166667 0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_C-F_C" body1="plate_CFJ" body2="plate_CEF" anchor="0.0166667 -0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_C-F_F" body1="plate_CFJ" body2="plate_CEF" anchor="0.0166667 0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_J-G_J" body1="plate_JGH" body2="plate_JFG" anchor="0.0166667 -0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_J-G_G" body1="plate_JGH" body2="plate_JFG" anchor="0.0166667 0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <joint name="couple_C" joint1="pivot_C" joint2="pivot_B" solref="0.0005" solimp="0.9999 0.9999"/>
  </equality>

  <actuator>
    <general name="drive" joint="pivot_B" ctrlrange="0.380251 1.0472" ctrllimited="true" input="pos" biastype="affine" gainprm="15.9947" biasprm="0 -15.9947 -0.509127"/>
  </actuator>

  <sensor>
    <jointpos joint="pivot_B" name="q_pivot_B"/>
    <jointpos joint="pivot_C" name="q_pivot_C"/>
    <jointpos joint="crease_J-B" name="q_crease_J-B"/>
    <jointpos joint="crease_C-J" name="q_crease_C-J"/>
    <jointpos joint="crease_B-I" name="q_crease_B-I"/>
    <jointpos joint="crease_E-C" name="q_crease_E-C"/>
    <jointpos joint="crease_J-H" name="q_crease_J-H"/>
    <jointpos joint="crease_F-J" name="q_crease_F-J"/>
  </sensor>

  <keyframe>
    <key name="home" qpos="1.01229 0.283467 1.01229 0.283467 0.283467 0.674407 0.283467 0.674407" ctrl="1.01229"/>
  </keyframe>
</mujoco>
