<mujoco model="9-plate_mechanism_pattern_0_symmetric_drive">
  <compiler angle="radian"/>

  <option timestep="0.00025" integrator="RK4"/>

  <size nkey="1"/>

  <statistic extent="0.3" center="0 0.129904 0.0858649"/>

  <visual>
    <global fovy="40" offwidth="1280" offheight="960"/>
    <quality shadowsize="2048"/>
    <headlight ambient="0.22 0.22 0.22" diffuse="0.28 0.28 0.28" specular="0 0 0"/>
    <map shadowclip="3"/>
  </visual>

  <asset>
    <texture type="skybox" colorspace="auto" name="sky" builtin="gradient" rgb1="0.8 0.84 0.9" rgb2="0.35 0.4 0.48" width="256" height="1536"/>
    <texture type="2d" colorspace="auto" name="floor" builtin="checker" rgb1="0.62 0.64 0.66" rgb2="0.54 0.56 0.58" width="256" height="256"/>
    <material name="floor" texture="floor" texrepeat="8 8"/>
    <material name="front" specular="0.1" shininess="0.3" rgba="0.8 0.55 0.3 1"/>
    <material name="back" specular="0.1" shininess="0.3" rgba="0.32 0.5 0.68 1"/>
    <material name="held" specular="0.1" shininess="0.3" rgba="0.55 0.55 0.55 1"/>
    <mesh name="plate_mesh_0" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.038453 -0.0288675 0.001 0.038453 -0.0288675 0.001 0 0.037735 0.001 -0.038453 -0.0288675 -0.001 0.038453 -0.0288675 -0.001 0 0.037735 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_0_front" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.038453 -0.0288675 0.001 0.038453 -0.0288675 0.001 0 0.037735 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_0_back" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.038453 -0.0288675 -0.001 0.038453 -0.0288675 -0.001 0 0.037735 -0.001" face="3 5 4 0 1 2 0 4 1 0 3 4 1 5 2 1 4 5 2 3 0 2 5 3"/>
    <mesh name="plate_mesh_1" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.05 -0.0288675 0.001 0.038453 -0.0288675 0.001 -0.0057735 0.047735 0.001 -0.05 -0.0288675 -0.001 0.038453 -0.0288675 -0.001 -0.0057735 0.047735 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_1_front" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.05 -0.0288675 0.001 0.038453 -0.0288675 0.001 -0.0057735 0.047735 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_1_back" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.05 -0.0288675 -0.001 0.038453 -0.0288675 -0.001 -0.0057735 0.047735 -0.001" face="3 5 4 0 1 2 0 4 1 0 3 4 1 5 2 1 4 5 2 3 0 2 5 3"/>
    <mesh name="plate_mesh_2" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.038453 -0.0288675 0.001 0.05 -0.0288675 0.001 0.0057735 0.047735 0.001 -0.038453 -0.0288675 -0.001 0.05 -0.0288675 -0.001 0.0057735 0.047735 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_2_front" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.038453 -0.0288675 0.001 0.05 -0.0288675 0.001 0.0057735 0.047735 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_2_back" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.038453 -0.0288675 -0.001 0.05 -0.0288675 -0.001 0.0057735 0.047735 -0.001" face="3 5 4 0 1 2 0 4 1 0 3 4 1 5 2 1 4 5 2 3 0 2 5 3"/>
    <mesh name="plate_mesh_3" vertex="-0.0166667 -0.0866025 0 0.0333333 0 0 -0.0166667 0.0866025 0 -0.00666667 -0.049282 0.001 0.0217863 0 0.001 -0.00666667 0.049282 0.001 -0.00666667 -0.049282 -0.001 0.0217863 0 -0.001 -0.00666667 0.049282 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_3_front" vertex="-0.0166667 -0.0866025 0 0.0333333 0 0 -0.0166667 0.0866025 0 -0.00666667 -0.049282 0.001 0.0217863 0 0.001 -0.00666667 0.049282 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_3_back" vertex="-0.0166667 -0.0866025 0 0.0333333 0 0 -0.0166667 0.0866025 0 -0.00666667 -0.049282 -0.001 0.0217863 0 -0.001 -0.00666667 0.049282 -0.001" face="3 5 4 0 1 2 0 4 1 0 3 4 1 5 2 1 4 5 2 3 0 2 5 3"/>
    <mesh name="plate_mesh_4" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 0.001 0.00666667 0.049282 0.001 -0.0217863 0 0.001 0.00666667 -0.049282 -0.001 0.00666667 0.049282 -0.001 -0.0217863 0 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_4_front" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 0.001 0.00666667 0.049282 0.001 -0.0217863 0 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_4_back" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 -0.001 0.00666667 0.049282 -0.001 -0.0217863 0 -0.001" face="3 5 4 0 1 2 0 4 1 0 3 4 1 5 2 1 4 5 2 3 0 2 5 3"/>
    <mesh name="plate_mesh_5" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 0.001 0.00666667 0.069282 0.001 -0.0275598 0.01 0.001 0.00666667 -0.049282 -0.001 0.00666667 0.069282 -0.001 -0.0275598 0.01 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_5_front" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 0.001 0.00666667 0.069282 0.001 -0.0275598 0.01 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_5_back" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 -0.001 0.00666667 0.069282 -0.001 -0.0275598 0.01 -0.001" face="3 5 4 0 1 2 0 4 1 0 3 4 1 5 2 1 4 5 2 3 0 2 5 3"/>
    <mesh name="plate_mesh_6" vertex="-0.0166667 -0.0866025 0 0.0333333 0 0 -0.0166667 0.0866025 0 -0.00666667 -0.049282 0.001 0.0275598 0.01 0.001 -0.00666667 0.069282 0.001 -0.00666667 -0.049282 -0.001 0.0275598 0.01 -0.001 -0.00666667 0.069282 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_6_front" vertex="-0.0166667 -0.0866025 0 0.0333333 0 0 -0.0166667 0.0866025 0 -0.00666667 -0.049282 0.001 0.0275598 0.01 0.001 -0.00666667 0.069282 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_6_back" vertex="-0.0166667 -0.0866025 0 0.0333333 0 0 -0.0166667 0.0866025 0 -0.00666667 -0.049282 -0.001 0.0275598 0.01 -0.001 -0.00666667 0.069282 -0.001" face="3 5 4 0 1 2 0 4 1 0 3 4 1 5 2 1 4 5 2 3 0 2 5 3"/>
  </asset>

  <worldbody>
    <geom name="floor" size="0.6 0.6 0.03" pos="0 0.129904 -0.047" type="plane" contype="0" conaffinity="0" material="floor"/>
    <camera name="overview" quat="0.864763 0.456229 0.0979226 0.185608" pos="0.128206 -0.239055 0.277367" fovy="40"/>
    <camera name="top" quat="1 0.0005 0 0" pos="0 0.133303 0.396858" fovy="40"/>
    <camera name="side" quat="0.546835 0.448298 0.448298 0.546835" pos="0.36653 0.0991177 0.124683" fovy="40"/>
    <light name="sun" pos="-0.3 -0.24 0.77173" dir="0.293198 0.460739 -0.837708" ambient="0.1 0.1 0.1" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1" type="directional"/>
    <body name="plate_BCJ" pos="0 0.0288675 0">
      <geom name="geom_BCJ" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_0"/>
      <geom name="visual_BCJ_front" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="held" mesh="plate_mesh_0_front"/>
      <geom name="visual_BCJ_back" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="held" mesh="plate_mesh_0_back"/>
      <body name="plate_ABI" pos="-0.1 0 0">
        <joint name="pivot_B" range="0 1.0472" ref="1.0472" damping="0.00190449" pos="0.05 -0.0288675 0" limited="true"/>
        <geom name="geom_ABI" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_1"/>
        <geom name="visual_ABI_front" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_1_front"/>
        <geom name="visual_ABI_back" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_1_back"/>
        <body name="plate_BHI" pos="0.0333333 0.057735 0">
          <joint name="crease_B-I" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.00190449" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0" limited="true"/>
          <geom name="geom_BHI" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_5"/>
          <geom name="visual_BHI_front" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_5_front"/>
          <geom name="visual_BHI_back" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_5_back"/>
        </body>
      </body>
      <body name="plate_CDE" pos="0.1 0 0">
        <joint name="pivot_C" range="0 1.0472" ref="1.0472" damping="0.00190449" pos="-0.05 -0.0288675 0" axis="0 0 -1" limited="true"/>
        <geom name="geom_CDE" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_2"/>
        <geom name="visual_CDE_front" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_2_front"/>
        <geom name="visual_CDE_back" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_2_back"/>
        <body name="plate_CEF" pos="-0.0333333 0.057735 0">
          <joint name="crease_E-C" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.00190449" pos="0.0333333 0 0" axis="0.5 0.866025 0" limited="true"/>
          <geom name="geom_CEF" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_6"/>
          <geom name="visual_CEF_front" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_6_front"/>
          <geom name="visual_CEF_back" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_6_back"/>
        </body>
      </body>
      <body name="plate_BJH" pos="-0.0333333 0.057735 0">
        <joint name="crease_J-B" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.00190449" pos="0.0333333 0 0" axis="0.5 0.866025 0" limited="true"/>
        <geom name="geom_BJH" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_3"/>
        <geom name="visual_BJH_front" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_3_front"/>
        <geom name="visual_BJH_back" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_3_back"/>
        <body name="plate_JGH" pos="0.0166667 0.0866025 0">
          <joint name="crease_J-H" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.00190449" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0" limited="true"/>
          <geom name="geom_JGH" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_5"/>
          <geom name="visual_JGH_front" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_5_front"/>
          <geom name="visual_JGH_back" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_5_back"/>
        </body>
      </body>
      <body name="plate_CFJ" pos="0.0333333 0.057735 0">
        <joint name="crease_C-J" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.00190449" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0" limited="true"/>
        <geom name="geom_CFJ" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_4"/>
        <geom name="visual_CFJ_front" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_4_front"/>
        <geom name="visual_CFJ_back" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_4_back"/>
        <body name="plate_JFG" pos="-0.0166667 0.0866025 0">
          <joint name="crease_F-J" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.00190449" pos="0.0333333 0 0" axis="0.5 0.866025 0" limited="true"/>
          <geom name="geom_JFG" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_6"/>
          <geom name="visual_JFG_front" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_6_front"/>
          <geom name="visual_JFG_back" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_6_back"/>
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
    <general name="drive" joint="pivot_B" ctrlrange="0.453559 1.0472" ctrllimited="true" input="pos" biastype="affine" gainprm="11.4738" biasprm="0 -11.4738 -0.365222"/>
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
    <key name="home" qpos="1.01229 0.283467 1.01229 0.283467 0.283467 0.674407 0.283467 0.674407" ctrl="1.00731"/>
  </keyframe>
</mujoco>
