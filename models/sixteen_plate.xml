<mujoco model="16-plate_mechanism_pattern_0_symmetric_drive">
  <compiler angle="radian"/>

  <option timestep="0.00025" integrator="RK4"/>

  <size nkey="1"/>

  <statistic extent="0.4" center="0 0.173205 0.111158"/>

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
    <mesh name="plate_mesh_2" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.038453 -0.0288675 0.001 0.038453 -0.0288675 0.001 0 0.037735 0.001 -0.038453 -0.0288675 -0.001 0.038453 -0.0288675 -0.001 0 0.037735 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_2_front" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.038453 -0.0288675 0.001 0.038453 -0.0288675 0.001 0 0.037735 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_2_back" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.038453 -0.0288675 -0.001 0.038453 -0.0288675 -0.001 0 0.037735 -0.001" face="3 5 4 0 1 2 0 4 1 0 3 4 1 5 2 1 4 5 2 3 0 2 5 3"/>
    <mesh name="plate_mesh_3" vertex="-0.0166667 -0.0866025 0 0.0333333 0 0 -0.0166667 0.0866025 0 -0.00666667 -0.049282 0.001 0.0217863 0 0.001 -0.00666667 0.049282 0.001 -0.00666667 -0.049282 -0.001 0.0217863 0 -0.001 -0.00666667 0.049282 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_3_front" vertex="-0.0166667 -0.0866025 0 0.0333333 0 0 -0.0166667 0.0866025 0 -0.00666667 -0.049282 0.001 0.0217863 0 0.001 -0.00666667 0.049282 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_3_back" vertex="-0.0166667 -0.0866025 0 0.0333333 0 0 -0.0166667 0.0866025 0 -0.00666667 -0.049282 -0.001 0.0217863 0 -0.001 -0.00666667 0.049282 -0.001" face="3 5 4 0 1 2 0 4 1 0 3 4 1 5 2 1 4 5 2 3 0 2 5 3"/>
    <mesh name="plate_mesh_4" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 0.001 0.00666667 0.049282 0.001 -0.0217863 0 0.001 0.00666667 -0.049282 -0.001 0.00666667 0.049282 -0.001 -0.0217863 0 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_4_front" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 0.001 0.00666667 0.049282 0.001 -0.0217863 0 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_4_back" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 -0.001 0.00666667 0.049282 -0.001 -0.0217863 0 -0.001" face="3 5 4 0 1 2 0 4 1 0 3 4 1 5 2 1 4 5 2 3 0 2 5 3"/>
    <mesh name="plate_mesh_5" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.038453 -0.0288675 0.001 0.05 -0.0288675 0.001 0.0057735 0.047735 0.001 -0.038453 -0.0288675 -0.001 0.05 -0.0288675 -0.001 0.0057735 0.047735 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_5_front" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.038453 -0.0288675 0.001 0.05 -0.0288675 0.001 0.0057735 0.047735 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_5_back" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.038453 -0.0288675 -0.001 0.05 -0.0288675 -0.001 0.0057735 0.047735 -0.001" face="3 5 4 0 1 2 0 4 1 0 3 4 1 5 2 1 4 5 2 3 0 2 5 3"/>
    <mesh name="plate_mesh_6" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 0.001 0.00666667 0.069282 0.001 -0.0275598 0.01 0.001 0.00666667 -0.049282 -0.001 0.00666667 0.069282 -0.001 -0.0275598 0.01 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_6_front" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 0.001 0.00666667 0.069282 0.001 -0.0275598 0.01 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_6_back" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 -0.001 0.00666667 0.069282 -0.001 -0.0275598 0.01 -0.001" face="3 5 4 0 1 2 0 4 1 0 3 4 1 5 2 1 4 5 2 3 0 2 5 3"/>
    <mesh name="plate_mesh_7" vertex="-0.0166667 -0.0866025 0 0.0333333 0 0 -0.0166667 0.0866025 0 -0.00666667 -0.049282 0.001 0.0275598 0.01 0.001 -0.00666667 0.069282 0.001 -0.00666667 -0.049282 -0.001 0.0275598 0.01 -0.001 -0.00666667 0.069282 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_7_front" vertex="-0.0166667 -0.0866025 0 0.0333333 0 0 -0.0166667 0.0866025 0 -0.00666667 -0.049282 0.001 0.0275598 0.01 0.001 -0.00666667 0.069282 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_7_back" vertex="-0.0166667 -0.0866025 0 0.0333333 0 0 -0.0166667 0.0866025 0 -0.00666667 -0.049282 -0.001 0.0275598 0.01 -0.001 -0.00666667 0.069282 -0.001" face="3 5 4 0 1 2 0 4 1 0 3 4 1 5 2 1 4 5 2 3 0 2 5 3"/>
    <mesh name="plate_mesh_8" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 0.001 0.00666667 0.069282 0.001 -0.0275598 0.01 0.001 0.00666667 -0.049282 -0.001 0.00666667 0.069282 -0.001 -0.0275598 0.01 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_8_front" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 0.001 0.00666667 0.069282 0.001 -0.0275598 0.01 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_8_back" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 -0.001 0.00666667 0.069282 -0.001 -0.0275598 0.01 -0.001" face="3 5 4 0 1 2 0 4 1 0 3 4 1 5 2 1 4 5 2 3 0 2 5 3"/>
    <mesh name="plate_mesh_9" vertex="-0.0166667 -0.0866025 0 0.0333333 0 0 -0.0166667 0.0866025 0 -0.00666667 -0.049282 0.001 0.0275598 0.01 0.001 -0.00666667 0.069282 0.001 -0.00666667 -0.049282 -0.001 0.0275598 0.01 -0.001 -0.00666667 0.069282 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_9_front" vertex="-0.0166667 -0.0866025 0 0.0333333 0 0 -0.0166667 0.0866025 0 -0.00666667 -0.049282 0.001 0.0275598 0.01 0.001 -0.00666667 0.069282 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_9_back" vertex="-0.0166667 -0.0866025 0 0.0333333 0 0 -0.0166667 0.0866025 0 -0.00666667 -0.049282 -0.001 0.0275598 0.01 -0.001 -0.00666667 0.069282 -0.001" face="3 5 4 0 1 2 0 4 1 0 3 4 1 5 2 1 4 5 2 3 0 2 5 3"/>
  </asset>

  <worldbody>
    <geom name="floor" size="0.8 0.8 0.04" pos="0 0.173205 -0.062" type="plane" contype="0" conaffinity="0" material="floor"/>
    <camera name="overview" quat="0.864763 0.456229 0.0979226 0.185608" pos="0.169072 -0.313406 0.362351" fovy="40"/>
    <camera name="top" quat="1 0.0005 0 0" pos="0 0.151506 0.57643" fovy="40"/>
    <camera name="side" quat="0.546835 0.448298 0.448298 0.546835" pos="0.479255 0.131105 0.160801" fovy="40"/>
    <light name="sun" pos="-0.4 -0.32 1.02232" dir="0.293198 0.460739 -0.837708" ambient="0.1 0.1 0.1" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1" type="directional"/>
    <body name="plate_0.1-0.2-1.1" pos="-0.05 0.0288675 0">
      <joint name="gauge_0.2" ref="0.523599" damping="0.00190449" pos="0.05 -0.0288675 0"/>
      <geom name="geom_0.1-0.2-1.1" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_0"/>
      <geom name="visual_0.1-0.2-1.1_front" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_0_front"/>
      <geom name="visual_0.1-0.2-1.1_back" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_0_back"/>
      <body name="plate_0.0-0.1-1.0" pos="-0.1 0 0">
        <joint name="pivot_0.1" range="0 1.0472" ref="1.0472" damping="0.00190449" pos="0.05 -0.0288675 0" limited="true"/>
        <geom name="geom_0.0-0.1-1.0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_1"/>
        <geom name="visual_0.0-0.1-1.0_front" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_1_front"/>
        <geom name="visual_0.0-0.1-1.0_back" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_1_back"/>
        <body name="plate_0.1-2.0-1.0" pos="0.0333333 0.057735 0">
          <joint name="crease_0.1-1.0" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.00190449" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0" limited="true"/>
          <geom name="geom_0.1-2.0-1.0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_6"/>
          <geom name="visual_0.1-2.0-1.0_front" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_6_front"/>
          <geom name="visual_0.1-2.0-1.0_back" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_6_back"/>
        </body>
      </body>
      <body name="plate_0.2-0.3-1.2" pos="0.1 0 0">
        <joint name="pivot_0.2" range="0 1.0472" ref="1.0472" damping="0.00190449" pos="-0.05 -0.0288675 0" axis="0 0 -1" limited="true"/>
        <geom name="geom_0.2-0.3-1.2" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_2"/>
        <geom name="visual_0.2-0.3-1.2_front" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_2_front"/>
        <geom name="visual_0.2-0.3-1.2_back" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_2_back"/>
        <body name="plate_0.3-0.4-1.3" pos="0.1 0 0">
          <joint name="pivot_0.3" range="0 1.0472" ref="1.0472" damping="0.00190449" pos="-0.05 -0.0288675 0" axis="0 0 -1" limited="true"/>
          <geom name="geom_0.3-0.4-1.3" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_5"/>
          <geom name="visual_0.3-0.4-1.3_front" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_5_front"/>
          <geom name="visual_0.3-0.4-1.3_back" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_5_back"/>
          <body name="plate_0.3-1.3-2.2" pos="-0.0333333 0.057735 0">
            <joint name="crease_1.3-0.3" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.00190449" pos="0.0333333 0 0" axis="0.5 0.866025 0" limited="true"/>
            <geom name="geom_0.3-1.3-2.2" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_7"/>
            <geom name="visual_0.3-1.3-2.2_front" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_7_front"/>
            <geom name="visual_0.3-1.3-2.2_back" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_7_back"/>
          </body>
        </body>
        <body name="plate_0.2-1.2-2.1" pos="-0.0333333 0.057735 0">
          <joint name="crease_1.2-0.2" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.00190449" pos="0.0333333 0 0" axis="0.5 0.866025 0" limited="true"/>
          <geom name="geom_0.2-1.2-2.1" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_3"/>
          <geom name="visual_0.2-1.2-2.1_front" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_3_front"/>
          <geom name="visual_0.2-1.2-2.1_back" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_3_back"/>
          <body name="plate_1.2-3.1-2.1" pos="0.0166667 0.0866025 0">
            <joint name="crease_1.2-2.1" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.00190449" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0" limited="true"/>
            <geom name="geom_1.2-3.1-2.1" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_4"/>
            <geom name="visual_1.2-3.1-2.1_front" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_4_front"/>
            <geom name="visual_1.2-3.1-2.1_back" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_4_back"/>
            <body name="plate_2.1-3.1-4.0" pos="-0.0166667 0.0866025 0">
              <joint name="crease_3.1-2.1" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.00190449" pos="0.0333333 0 0" axis="0.5 0.866025 0" limited="true"/>
              <geom name="geom_2.1-3.1-4.0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_9"/>
              <geom name="visual_2.1-3.1-4.0_front" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_9_front"/>
              <geom name="visual_2.1-3.1-4.0_back" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_9_back"/>
            </body>
          </body>
        </body>
        <body name="plate_0.3-2.2-1.2" pos="0.0333333 0.057735 0">
          <joint name="crease_0.3-1.2" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.00190449" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0" limited="true"/>
          <geom name="geom_0.3-2.2-1.2" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_4"/>
          <geom name="visual_0.3-2.2-1.2_front" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_4_front"/>
          <geom name="visual_0.3-2.2-1.2_back" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_4_back"/>
          <body name="plate_1.2-2.2-3.1" pos="-0.0166667 0.0866025 0">
            <joint name="crease_2.2-1.2" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.00190449" pos="0.0333333 0 0" axis="0.5 0.866025 0" limited="true"/>
            <geom name="geom_1.2-2.2-3.1" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_7"/>
            <geom name="visual_1.2-2.2-3.1_front" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_7_front"/>
            <geom name="visual_1.2-2.2-3.1_back" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_7_back"/>
          </body>
        </body>
      </body>
      <body name="plate_0.1-1.1-2.0" pos="-0.0333333 0.057735 0">
        <joint name="crease_1.1-0.1" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.00190449" pos="0.0333333 0 0" axis="0.5 0.866025 0" limited="true"/>
        <geom name="geom_0.1-1.1-2.0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_3"/>
        <geom name="visual_0.1-1.1-2.0_front" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_3_front"/>
        <geom name="visual_0.1-1.1-2.0_back" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_3_back"/>
        <body name="plate_1.1-3.0-2.0" pos="0.0166667 0.0866025 0">
          <joint name="crease_1.1-2.0" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.00190449" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0" limited="true"/>
          <geom name="geom_1.1-3.0-2.0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_6"/>
          <geom name="visual_1.1-3.0-2.0_front" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_6_front"/>
          <geom name="visual_1.1-3.0-2.0_back" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_6_back"/>
        </body>
      </body>
      <body name="plate_0.2-2.1-1.1" pos="0.0333333 0.057735 0">
        <joint name="crease_0.2-1.1" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.00190449" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0" limited="true"/>
        <geom name="geom_0.2-2.1-1.1" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_4"/>
        <geom name="visual_0.2-2.1-1.1_front" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_4_front"/>
        <geom name="visual_0.2-2.1-1.1_back" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_4_back"/>
        <body name="plate_1.1-2.1-3.0" pos="-0.0166667 0.0866025 0">
          <joint name="crease_2.1-1.1" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.00190449" pos="0.0333333 0 0" axis="0.5 0.866025 0" limited="true"/>
          <geom name="geom_1.1-2.1-3.0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_3"/>
          <geom name="visual_1.1-2.1-3.0_front" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_3_front"/>
          <geom name="visual_1.1-2.1-3.0_back" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_3_back"/>
          <body name="plate_2.1-4.0-3.0" pos="0.0166667 0.0866025 0">
            <joint name="crease_2.1-3.0" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.00190449" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0" limited="true"/>
            <geom name="geom_2.1-4.0-3.0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_8"/>
            <geom name="visual_2.1-4.0-3.0_front" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_8_front"/>
            <geom name="visual_2.1-4.0-3.0_back" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_8_back"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="plate_0.1-0.2-1.1" body2="plate_0.0-0.1-1.0"/>
    <exclude body1="plate_0.0-0.1-1.0" body2="plate_0.1-2.0-1.0"/>
    <exclude body1="plate_0.0-0.1-1.0" body2="plate_0.1-1.1-2.0"/>
    <exclude body1="plate_0.1-0.2-1.1" body2="plate_0.2-0.3-1.2"/>
    <exclude body1="plate_0.1-0.2-1.1" body2="plate_0.1-2.0-1.0"/>
    <exclude body1="plate_0.1-0.2-1.1" body2="plate_0.1-1.1-2.0"/>
    <exclude body1="plate_0.1-0.2-1.1" body2="plate_0.2-2.1-1.1"/>
    <exclude body1="plate_0.1-0.2-1.1" body2="plate_0.2-1.2-2.1"/>
    <exclude body1="plate_0.1-0.2-1.1" body2="plate_1.1-3.0-2.0"/>
    <exclude body1="plate_0.1-0.2-1.1" body2="plate_1.1-2.1-3.0"/>
    <exclude body1="plate_0.2-0.3-1.2" body2="plate_0.3-0.4-1.3"/>
    <exclude body1="plate_0.2-0.3-1.2" body2="plate_0.2-2.1-1.1"/>
    <exclude body1="plate_0.2-0.3-1.2" body2="plate_0.2-1.2-2.1"/>
    <exclude body1="plate_0.2-0.3-1.2" body2="plate_0.3-2.2-1.2"/>
    <exclude body1="plate_0.2-0.3-1.2" body2="plate_0.3-1.3-2.2"/>
    <exclude body1="plate_0.2-0.3-1.2" body2="plate_1.2-3.1-2.1"/>
    <exclude body1="plate_0.2-0.3-1.2" body2="plate_1.2-2.2-3.1"/>
    <exclude body1="plate_0.3-0.4-1.3" body2="plate_0.3-2.2-1.2"/>
    <exclude body1="plate_0.3-0.4-1.3" body2="plate_0.3-1.3-2.2"/>
    <exclude body1="plate_0.1-2.0-1.0" body2="plate_0.1-1.1-2.0"/>
    <exclude body1="plate_0.1-2.0-1.0" body2="plate_1.1-3.0-2.0"/>
    <exclude body1="plate_0.1-1.1-2.0" body2="plate_0.2-2.1-1.1"/>
    <exclude body1="plate_0.1-1.1-2.0" body2="plate_1.1-3.0-2.0"/>
    <exclude body1="plate_0.1-1.1-2.0" body2="plate_1.1-2.1-3.0"/>
    <exclude body1="plate_0.2-1.2-2.1" body2="plate_0.2-2.1-1.1"/>
    <exclude body1="plate_1.1-3.0-2.0" body2="plate_0.2-2.1-1.1"/>
    <exclude body1="plate_0.2-2.1-1.1" body2="plate_1.1-2.1-3.0"/>
    <exclude body1="plate_1.2-3.1-2.1" body2="plate_0.2-2.1-1.1"/>
    <exclude body1="plate_0.2-2.1-1.1" body2="plate_2.1-4.0-3.0"/>
    <exclude body1="plate_2.1-3.1-4.0" body2="plate_0.2-2.1-1.1"/>
    <exclude body1="plate_0.2-1.2-2.1" body2="plate_0.3-2.2-1.2"/>
    <exclude body1="plate_0.2-1.2-2.1" body2="plate_1.1-2.1-3.0"/>
    <exclude body1="plate_0.2-1.2-2.1" body2="plate_1.2-3.1-2.1"/>
    <exclude body1="plate_0.2-1.2-2.1" body2="plate_1.2-2.2-3.1"/>
    <exclude body1="plate_0.2-1.2-2.1" body2="plate_2.1-4.0-3.0"/>
    <exclude body1="plate_0.2-1.2-2.1" body2="plate_2.1-3.1-4.0"/>
    <exclude body1="plate_0.3-1.3-2.2" body2="plate_0.3-2.2-1.2"/>
    <exclude body1="plate_1.2-3.1-2.1" body2="plate_0.3-2.2-1.2"/>
    <exclude body1="plate_0.3-2.2-1.2" body2="plate_1.2-2.2-3.1"/>
    <exclude body1="plate_0.3-1.3-2.2" body2="plate_1.2-2.2-3.1"/>
    <exclude body1="plate_1.1-3.0-2.0" body2="plate_1.1-2.1-3.0"/>
    <exclude body1="plate_1.1-3.0-2.0" body2="plate_2.1-4.0-3.0"/>
    <exclude body1="plate_1.2-3.1-2.1" body2="plate_1.1-2.1-3.0"/>
    <exclude body1="plate_1.1-2.1-3.0" body2="plate_2.1-4.0-3.0"/>
    <exclude body1="plate_2.1-3.1-4.0" body2="plate_1.1-2.1-3.0"/>
    <exclude body1="plate_1.2-3.1-2.1" body2="plate_1.2-2.2-3.1"/>
    <exclude body1="plate_1.2-3.1-2.1" body2="plate_2.1-4.0-3.0"/>
    <exclude body1="plate_1.2-3.1-2.1" body2="plate_2.1-3.1-4.0"/>
    <exclude body1="plate_2.1-3.1-4.0" body2="plate_1.2-2.2-3.1"/>
    <exclude body1="plate_2.1-3.1-4.0" body2="plate_2.1-4.0-3.0"/>
  </contact>

  <equality>
    <connect name="loop_0.1-2.0_0.1" body1="plate_0.1-2.0-1.0" body2="plate_0.1-1.1-2.0" anchor="0.0166667 -0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_0.1-2.0_2.0" body1="plate_0.1-2.0-1.0" body2="plate_0.1-1.1-2.0" anchor="0.0166667 0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_0.2-2.1_0.2" body1="plate_0.2-2.1-1.1" body2="plate_0.2-1.2-2.1" anchor="0.0166667 -0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_0.2-2.1_2.1" body1="plate_0.2-2.1-1.1" body2="plate_0.2-1.2-2.1" anchor="0.0166667 0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_0.3-2.2_0.3" body1="plate_0.3-2.2-1.2" body2="plate_0.3-1.3-2.2" anchor="0.0166667 -0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_0.3-2.2_2.2" body1="plate_0.3-2.2-1.2" body2="plate_0.3-1.3-2.2" anchor="0.0166667 0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_1.1-3.0_1.1" body1="plate_1.1-3.0-2.0" body2="plate_1.1-2.1-3.0" anchor="0.0166667 -0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_1.1-3.0_3.0" body1="plate_1.1-3.0-2.0" body2="plate_1.1-2.1-3.0" anchor="0.0166667 0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_1.2-3.1_1.2" body1="plate_1.2-3.1-2.1" body2="plate_1.2-2.2-3.1" anchor="0.0166667 -0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_1.2-3.1_3.1" body1="plate_1.2-3.1-2.1" body2="plate_1.2-2.2-3.1" anchor="0.0166667 0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_2.1-4.0_2.1" body1="plate_2.1-4.0-3.0" body2="plate_2.1-3.1-4.0" anchor="0.0166667 -0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_2.1-4.0_4.0" body1="plate_2.1-4.0-3.0" body2="plate_2.1-3.1-4.0" anchor="0.0166667 0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <joint name="gauge_0.2" joint1="gauge_0.2" joint2="pivot_0.2" polycoef="0 0.5 0 0 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <joint name="couple_0.2" joint1="pivot_0.2" joint2="pivot_0.1" solref="0.0005" solimp="0.9999 0.9999"/>
    <joint name="couple_0.3" joint1="pivot_0.3" joint2="pivot_0.1" solref="0.0005" solimp="0.9999 0.9999"/>
  </equality>

  <actuator>
    <general name="drive" joint="pivot_0.1" ctrlrange="0.453559 1.0472" ctrllimited="true" input="pos" biastype="affine" gainprm="79.5903" biasprm="0 -79.5903 -2.53344"/>
  </actuator>

  <sensor>
    <jointpos joint="pivot_0.1" name="q_pivot_0.1"/>
    <jointpos joint="pivot_0.2" name="q_pivot_0.2"/>
    <jointpos joint="pivot_0.3" name="q_pivot_0.3"/>
    <jointpos joint="crease_1.1-0.1" name="q_crease_1.1-0.1"/>
    <jointpos joint="crease_0.2-1.1" name="q_crease_0.2-1.1"/>
    <jointpos joint="crease_0.1-1.0" name="q_crease_0.1-1.0"/>
    <jointpos joint="crease_1.2-0.2" name="q_crease_1.2-0.2"/>
    <jointpos joint="crease_0.3-1.2" name="q_crease_0.3-1.2"/>
    <jointpos joint="crease_1.1-2.0" name="q_crease_1.1-2.0"/>
    <jointpos joint="crease_2.1-1.1" name="q_crease_2.1-1.1"/>
    <jointpos joint="crease_1.3-0.3" name="q_crease_1.3-0.3"/>
    <jointpos joint="crease_1.2-2.1" name="q_crease_1.2-2.1"/>
    <jointpos joint="crease_2.2-1.2" name="q_crease_2.2-1.2"/>
    <jointpos joint="crease_2.1-3.0" name="q_crease_2.1-3.0"/>
    <jointpos joint="crease_3.1-2.1" name="q_crease_3.1-2.1"/>
    <jointpos joint="gauge_0.2" name="q_gauge_0.2"/>
  </sensor>

  <keyframe>
    <key name="home" qpos="0.506145 1.01229 0.283467 1.01229 1.01229 0.283467 0.283467 0.674407 0.853093 0.283467 0.674407 0.283467 0.674407 0.283467 0.674407 0.853093" ctrl="1.00997"/>
  </keyframe>
</mujoco>
