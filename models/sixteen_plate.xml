<mujoco model="16_plate_lattice__pattern_0">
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
    <mesh name="plate_mesh_0_back" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.038453 -0.0288675 -0.001 0.038453 -0.0288675 -0.001 0 0.037735 -0.001" face="3 5 4 0 1 2 3 4 1 3 1 0 4 5 2 4 2 1 5 3 0 5 0 2"/>
    <mesh name="plate_mesh_1" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.05 -0.0288675 0.001 0.038453 -0.0288675 0.001 -0.0057735 0.047735 0.001 -0.05 -0.0288675 -0.001 0.038453 -0.0288675 -0.001 -0.0057735 0.047735 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_1_front" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.05 -0.0288675 0.001 0.038453 -0.0288675 0.001 -0.0057735 0.047735 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_1_back" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.05 -0.0288675 -0.001 0.038453 -0.0288675 -0.001 -0.0057735 0.047735 -0.001" face="3 5 4 0 1 2 3 4 1 3 1 0 4 5 2 4 2 1 5 3 0 5 0 2"/>
    <mesh name="plate_mesh_2" vertex="-0.0166667 -0.0866025 0 0.0333333 0 0 -0.0166667 0.0866025 0 -0.00666667 -0.049282 0.001 0.0217863 0 0.001 -0.00666667 0.049282 0.001 -0.00666667 -0.049282 -0.001 0.0217863 0 -0.001 -0.00666667 0.049282 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_2_front" vertex="-0.0166667 -0.0866025 0 0.0333333 0 0 -0.0166667 0.0866025 0 -0.00666667 -0.049282 0.001 0.0217863 0 0.001 -0.00666667 0.049282 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_2_back" vertex="-0.0166667 -0.0866025 0 0.0333333 0 0 -0.0166667 0.0866025 0 -0.00666667 -0.049282 -0.001 0.0217863 0 -0.001 -0.00666667 0.049282 -0.001" face="3 5 4 0 1 2 3 4 1 3 1 0 4 5 2 4 2 1 5 3 0 5 0 2"/>
    <mesh name="plate_mesh_3" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 0.001 0.00666667 0.049282 0.001 -0.0217863 0 0.001 0.00666667 -0.049282 -0.001 0.00666667 0.049282 -0.001 -0.0217863 0 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_3_front" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 0.001 0.00666667 0.049282 0.001 -0.0217863 0 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_3_back" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 -0.001 0.00666667 0.049282 -0.001 -0.0217863 0 -0.001" face="3 5 4 0 1 2 3 4 1 3 1 0 4 5 2 4 2 1 5 3 0 5 0 2"/>
    <mesh name="plate_mesh_4" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.038453 -0.0288675 0.001 0.05 -0.0288675 0.001 0.0057735 0.047735 0.001 -0.038453 -0.0288675 -0.001 0.05 -0.0288675 -0.001 0.0057735 0.047735 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_4_front" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.038453 -0.0288675 0.001 0.05 -0.0288675 0.001 0.0057735 0.047735 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_4_back" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.038453 -0.0288675 -0.001 0.05 -0.0288675 -0.001 0.0057735 0.047735 -0.001" face="3 5 4 0 1 2 3 4 1 3 1 0 4 5 2 4 2 1 5 3 0 5 0 2"/>
    <mesh name="plate_mesh_5" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 0.001 0.00666667 0.069282 0.001 -0.0275598 0.01 0.001 0.00666667 -0.049282 -0.001 0.00666667 0.069282 -0.001 -0.0275598 0.01 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_5_front" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 0.001 0.00666667 0.069282 0.001 -0.0275598 0.01 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_5_back" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 -0.001 0.00666667 0.069282 -0.001 -0.0275598 0.01 -0.001" face="3 5 4 0 1 2 3 4 1 3 1 0 4 5 2 4 2 1 5 3 0 5 0 2"/>
    <mesh name="plate_mesh_6" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 0.001 0.00666667 0.069282 0.001 -0.0275598 0.01 0.001 0.00666667 -0.049282 -0.001 0.00666667 0.069282 -0.001 -0.0275598 0.01 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_6_front" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 0.001 0.00666667 0.069282 0.001 -0.0275598 0.01 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_6_back" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 -0.001 0.00666667 0.069282 -0.001 -0.0275598 0.01 -0.001" face="3 5 4 0 1 2 3 4 1 3 1 0 4 5 2 4 2 1 5 3 0 5 0 2"/>
    <mesh name="plate_mesh_7" vertex="-0.0166667 -0.0866025 0 0.0333333 0 0 -0.0166667 0.0866025 0 -0.00666667 -0.049282 0.001 0.0275598 0.01 0.001 -0.00666667 0.069282 0.001 -0.00666667 -0.049282 -0.001 0.0275598 0.01 -0.001 -0.00666667 0.069282 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_7_front" vertex="-0.0166667 -0.0866025 0 0.0333333 0 0 -0.0166667 0.0866025 0 -0.00666667 -0.049282 0.001 0.0275598 0.01 0.001 -0.00666667 0.069282 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_7_back" vertex="-0.0166667 -0.0866025 0 0.0333333 0 0 -0.0166667 0.0866025 0 -0.00666667 -0.049282 -0.001 0.0275598 0.01 -0.001 -0.00666667 0.069282 -0.001" face="3 5 4 0 1 2 3 4 1 3 1 0 4 5 2 4 2 1 5 3 0 5 0 2"/>
    <mesh name="plate_mesh_8" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 0.001 0.00666667 0.049282 0.001 -0.0217863 0 0.001 0.00666667 -0.049282 -0.001 0.00666667 0.049282 -0.001 -0.0217863 0 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_8_front" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 0.001 0.00666667 0.049282 0.001 -0.0217863 0 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_8_back" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 -0.001 0.00666667 0.049282 -0.001 -0.0217863 0 -0.001" face="3 5 4 0 1 2 3 4 1 3 1 0 4 5 2 4 2 1 5 3 0 5 0 2"/>
  </asset>

  <worldbody>
    <geom name="floor" size="0.8 0.8 0.04" pos="0 0.173205 -0.062" type="plane" contype="0" conaffinity="0" material="floor"/>
    <camera name="overview" quat="0.864763 0.456229 0.0979226 0.185608" pos="0.169584 -0.314424 0.363863" fovy="40"/>
    <camera name="top" quat="1 0.0005 0 0" pos="0 0.151014 0.577883" fovy="40"/>
    <camera name="side" quat="0.546835 0.448298 0.448298 0.546835" pos="0.477037 0.130851 0.159524" fovy="40"/>
    <light name="sun" pos="-0.4 -0.32 1.02232" dir="0.293198 0.460739 -0.837708" ambient="0.1 0.1 0.1" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1" type="directional"/>
    <body name="plate_p1" pos="-0.05 0.0288675 0">
      <geom name="geom_p1_0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_0"/>
      <geom name="visual_p1_front_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="held" mesh="plate_mesh_0_front"/>
      <geom name="visual_p1_back_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="held" mesh="plate_mesh_0_back"/>
      <body name="plate_p0" pos="-0.1 0 0">
        <joint name="pivot_v1" damping="0.000824668" pos="0.05 -0.0288675 0" axis="0 0 -1"/>
        <geom name="geom_p0_0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_1"/>
        <geom name="visual_p0_front_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_1_front"/>
        <geom name="visual_p0_back_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_1_back"/>
        <body name="plate_p4" pos="0.0333333 0.057735 0">
          <joint name="crease_0.1-1.0" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.000824668" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0" limited="true"/>
          <geom name="geom_p4_0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_5"/>
          <geom name="visual_p4_front_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_5_front"/>
          <geom name="visual_p4_back_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_5_back"/>
        </body>
      </body>
      <body name="plate_p2" pos="0.1 0 0">
        <joint name="pivot_v2" damping="0.000824668" pos="-0.05 -0.0288675 0"/>
        <geom name="geom_p2_0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_0"/>
        <geom name="visual_p2_front_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_0_front"/>
        <geom name="visual_p2_back_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_0_back"/>
        <body name="plate_p3" pos="0.1 0 0">
          <joint name="pivot_v3" damping="0.000824668" pos="-0.05 -0.0288675 0"/>
          <geom name="geom_p3_0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_4"/>
          <geom name="visual_p3_front_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_4_front"/>
          <geom name="visual_p3_back_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_4_back"/>
          <body name="plate_p9" pos="-0.0333333 0.057735 0">
            <joint name="crease_1.3-0.3" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.000824668" pos="0.0333333 0 0" axis="0.5 0.866025 0" limited="true"/>
            <geom name="geom_p9_0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_7"/>
            <geom name="visual_p9_front_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_7_front"/>
            <geom name="visual_p9_back_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_7_back"/>
          </body>
        </body>
        <body name="plate_p7" pos="-0.0333333 0.057735 0">
          <joint name="crease_1.2-0.2" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.000824668" pos="0.0333333 0 0" axis="0.5 0.866025 0" limited="true"/>
          <geom name="geom_p7_0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_2"/>
          <geom name="visual_p7_front_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_2_front"/>
          <geom name="visual_p7_back_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_2_back"/>
          <body name="plate_p12" pos="0.0166667 0.0866025 0">
            <joint name="crease_1.2-2.1" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.000824668" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0" limited="true"/>
            <geom name="geom_p12_0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_8"/>
            <geom name="visual_p12_front_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_8_front"/>
            <geom name="visual_p12_back_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_8_back"/>
            <body name="plate_p15" pos="-0.0166667 0.0866025 0">
              <joint name="crease_3.1-2.1" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.000824668" pos="0.0333333 0 0" axis="0.5 0.866025 0" limited="true"/>
              <geom name="geom_p15_0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_7"/>
              <geom name="visual_p15_front_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_7_front"/>
              <geom name="visual_p15_back_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_7_back"/>
            </body>
          </body>
        </body>
        <body name="plate_p8" pos="0.0333333 0.057735 0">
          <joint name="crease_0.3-1.2" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.000824668" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0" limited="true"/>
          <geom name="geom_p8_0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_3"/>
          <geom name="visual_p8_front_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_3_front"/>
          <geom name="visual_p8_back_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_3_back"/>
          <body name="plate_p13" pos="-0.0166667 0.0866025 0">
            <joint name="crease_2.2-1.2" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.000824668" pos="0.0333333 0 0" axis="0.5 0.866025 0" limited="true"/>
            <geom name="geom_p13_0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_7"/>
            <geom name="visual_p13_front_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_7_front"/>
            <geom name="visual_p13_back_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_7_back"/>
          </body>
        </body>
      </body>
      <body name="plate_p5" pos="-0.0333333 0.057735 0">
        <joint name="crease_1.1-0.1" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.000824668" pos="0.0333333 0 0" axis="0.5 0.866025 0" limited="true"/>
        <geom name="geom_p5_0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_2"/>
        <geom name="visual_p5_front_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_2_front"/>
        <geom name="visual_p5_back_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_2_back"/>
        <body name="plate_p10" pos="0.0166667 0.0866025 0">
          <joint name="crease_1.1-2.0" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.000824668" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0" limited="true"/>
          <geom name="geom_p10_0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_6"/>
          <geom name="visual_p10_front_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_6_front"/>
          <geom name="visual_p10_back_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_6_back"/>
        </body>
      </body>
      <body name="plate_p6" pos="0.0333333 0.057735 0">
        <joint name="crease_0.2-1.1" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.000824668" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0" limited="true"/>
        <geom name="geom_p6_0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_3"/>
        <geom name="visual_p6_front_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_3_front"/>
        <geom name="visual_p6_back_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_3_back"/>
        <body name="plate_p11" pos="-0.0166667 0.0866025 0">
          <joint name="crease_2.1-1.1" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.000824668" pos="0.0333333 0 0" axis="0.5 0.866025 0" limited="true"/>
          <geom name="geom_p11_0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_2"/>
          <geom name="visual_p11_front_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_2_front"/>
          <geom name="visual_p11_back_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_2_back"/>
          <body name="plate_p14" pos="0.0166667 0.0866025 0">
            <joint name="crease_2.1-3.0" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.000824668" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0" limited="true"/>
            <geom name="geom_p14_0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_5"/>
            <geom name="visual_p14_front_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_5_front"/>
            <geom name="visual_p14_back_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_5_back"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="plate_p1" body2="plate_p0"/>
    <exclude body1="plate_p0" body2="plate_p4"/>
    <exclude body1="plate_p0" body2="plate_p5"/>
    <exclude body1="plate_p1" body2="plate_p2"/>
    <exclude body1="plate_p1" body2="plate_p4"/>
    <exclude body1="plate_p1" body2="plate_p5"/>
    <exclude body1="plate_p1" body2="plate_p6"/>
    <exclude body1="plate_p1" body2="plate_p7"/>
    <exclude body1="plate_p1" body2="plate_p10"/>
    <exclude body1="plate_p1" body2="plate_p11"/>
    <exclude body1="plate_p2" body2="plate_p3"/>
    <exclude body1="plate_p2" body2="plate_p6"/>
    <exclude body1="plate_p2" body2="plate_p7"/>
    <exclude body1="plate_p2" body2="plate_p8"/>
    <exclude body1="plate_p2" body2="plate_p9"/>
    <exclude body1="plate_p2" body2="plate_p12"/>
    <exclude body1="plate_p2" body2="plate_p13"/>
    <exclude body1="plate_p3" body2="plate_p8"/>
    <exclude body1="plate_p3" body2="plate_p9"/>
    <exclude body1="plate_p4" body2="plate_p5"/>
    <exclude body1="plate_p4" body2="plate_p10"/>
    <exclude body1="plate_p5" body2="plate_p6"/>
    <exclude body1="plate_p5" body2="plate_p10"/>
    <exclude body1="plate_p5" body2="plate_p11"/>
    <exclude body1="plate_p7" body2="plate_p6"/>
    <exclude body1="plate_p10" body2="plate_p6"/>
    <exclude body1="plate_p6" body2="plate_p11"/>
    <exclude body1="plate_p12" body2="plate_p6"/>
    <exclude body1="plate_p6" body2="plate_p14"/>
    <exclude body1="plate_p15" body2="plate_p6"/>
    <exclude body1="plate_p7" body2="plate_p8"/>
    <exclude body1="plate_p7" body2="plate_p11"/>
    <exclude body1="plate_p7" body2="plate_p12"/>
    <exclude body1="plate_p7" body2="plate_p13"/>
    <exclude body1="plate_p7" body2="plate_p14"/>
    <exclude body1="plate_p7" body2="plate_p15"/>
    <exclude body1="plate_p9" body2="plate_p8"/>
    <exclude body1="plate_p12" body2="plate_p8"/>
    <exclude body1="plate_p8" body2="plate_p13"/>
    <exclude body1="plate_p9" body2="plate_p13"/>
    <exclude body1="plate_p10" body2="plate_p11"/>
    <exclude body1="plate_p10" body2="plate_p14"/>
    <exclude body1="plate_p12" body2="plate_p11"/>
    <exclude body1="plate_p11" body2="plate_p14"/>
    <exclude body1="plate_p15" body2="plate_p11"/>
    <exclude body1="plate_p12" body2="plate_p13"/>
    <exclude body1="plate_p12" body2="plate_p14"/>
    <exclude body1="plate_p12" body2="plate_p15"/>
    <exclude body1="plate_p15" body2="plate_p13"/>
    <exclude body1="plate_p15" body2="plate_p14"/>
  </contact>

  <equality>
    <connect name="loop_0.1-2.0_v1" body1="plate_p4" body2="plate_p5" anchor="0.0166667 -0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_0.1-2.0_v9" body1="plate_p4" body2="plate_p5" anchor="0.0166667 0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_0.2-2.1_v2" body1="plate_p6" body2="plate_p7" anchor="0.0166667 -0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_0.2-2.1_v10" body1="plate_p6" body2="plate_p7" anchor="0.0166667 0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_0.3-2.2_v3" body1="plate_p8" body2="plate_p9" anchor="0.0166667 -0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_0.3-2.2_v11" body1="plate_p8" body2="plate_p9" anchor="0.0166667 0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_1.1-3.0_v6" body1="plate_p10" body2="plate_p11" anchor="0.0166667 -0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_1.1-3.0_v12" body1="plate_p10" body2="plate_p11" anchor="0.0166667 0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_1.2-3.1_v7" body1="plate_p12" body2="plate_p13" anchor="0.0166667 -0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_1.2-3.1_v13" body1="plate_p12" body2="plate_p13" anchor="0.0166667 0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_2.1-4.0_v10" body1="plate_p14" body2="plate_p15" anchor="0.0166667 -0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_2.1-4.0_v14" body1="plate_p14" body2="plate_p15" anchor="0.0166667 0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <joint name="couple_v2" joint1="pivot_v2" joint2="pivot_v1" solref="0.0005" solimp="0.9999 0.9999"/>
    <joint name="couple_v3" joint1="pivot_v3" joint2="pivot_v1" solref="0.0005" solimp="0.9999 0.9999"/>
  </equality>

  <actuator>
    <general name="drive_pivots" joint="pivot_v1" ctrlrange="-3.14159 3.14159" ctrllimited="true" input="pos" biastype="affine" gainprm="81.2632" biasprm="0 -81.2632 -2.00839"/>
  </actuator>

  <sensor>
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
    <jointpos joint="pivot_v1" name="q_pivot_v1"/>
    <jointpos joint="pivot_v2" name="q_pivot_v2"/>
    <jointpos joint="pivot_v3" name="q_pivot_v3"/>
  </sensor>

  <keyframe>
    <key name="home" qpos="0.0349066 0.283467 0.0349066 0.0349066 0.283467 0.283467 0.674407 0.853093 0.283467 0.674407 0.283467 0.674407 0.283467 0.674407 0.853093" ctrl="0.0371766"/>
  </keyframe>
</mujoco>
