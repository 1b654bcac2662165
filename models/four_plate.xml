<mujoco model="4_plate_lattice__pattern_0">
  <compiler angle="radian"/>

  <option timestep="0.00025" integrator="RK4"/>

  <size nkey="1"/>

  <statistic extent="0.2" center="0 0.0866025 0.0431398"/>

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
    <mesh name="plate_mesh_0" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.05 -0.0288675 0.001 0.038453 -0.0288675 0.001 -0.0057735 0.047735 0.001 -0.05 -0.0288675 -0.001 0.038453 -0.0288675 -0.001 -0.0057735 0.047735 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_0_front" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.05 -0.0288675 0.001 0.038453 -0.0288675 0.001 -0.0057735 0.047735 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_0_back" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.05 -0.0288675 -0.001 0.038453 -0.0288675 -0.001 -0.0057735 0.047735 -0.001" face="3 5 4 0 1 2 3 4 1 3 1 0 4 5 2 4 2 1 5 3 0 5 0 2"/>
    <mesh name="plate_mesh_1" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.038453 -0.0288675 0.001 0.05 -0.0288675 0.001 0.0057735 0.047735 0.001 -0.038453 -0.0288675 -0.001 0.05 -0.0288675 -0.001 0.0057735 0.047735 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_1_front" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.038453 -0.0288675 0.001 0.05 -0.0288675 0.001 0.0057735 0.047735 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_1_back" vertex="-0.05 -0.0288675 0 0.05 -0.0288675 0 0 0.057735 0 -0.038453 -0.0288675 -0.001 0.05 -0.0288675 -0.001 0.0057735 0.047735 -0.001" face="3 5 4 0 1 2 3 4 1 3 1 0 4 5 2 4 2 1 5 3 0 5 0 2"/>
    <mesh name="plate_mesh_2" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 0.001 0.00666667 0.069282 0.001 -0.0275598 0.01 0.001 0.00666667 -0.049282 -0.001 0.00666667 0.069282 -0.001 -0.0275598 0.01 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_2_front" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 0.001 0.00666667 0.069282 0.001 -0.0275598 0.01 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_2_back" vertex="0.0166667 -0.0866025 0 0.0166667 0.0866025 0 -0.0333333 0 0 0.00666667 -0.049282 -0.001 0.00666667 0.069282 -0.001 -0.0275598 0.01 -0.001" face="3 5 4 0 1 2 3 4 1 3 1 0 4 5 2 4 2 1 5 3 0 5 0 2"/>
    <mesh name="plate_mesh_3" vertex="-0.0166667 -0.0866025 0 0.0333333 0 0 -0.0166667 0.0866025 0 -0.00666667 -0.049282 0.001 0.0275598 0.01 0.001 -0.00666667 0.069282 0.001 -0.00666667 -0.049282 -0.001 0.0275598 0.01 -0.001 -0.00666667 0.069282 -0.001" face="3 4 5 6 8 7 3 1 4 3 0 1 0 7 1 0 6 7 4 2 5 4 1 2 1 8 2 1 7 8 5 0 3 5 2 0 2 6 0 2 8 6"/>
    <mesh name="plate_mesh_3_front" vertex="-0.0166667 -0.0866025 0 0.0333333 0 0 -0.0166667 0.0866025 0 -0.00666667 -0.049282 0.001 0.0275598 0.01 0.001 -0.00666667 0.069282 0.001" face="3 4 5 0 2 1 3 1 4 3 0 1 4 2 5 4 1 2 5 0 3 5 2 0"/>
    <mesh name="plate_mesh_3_back" vertex="-0.0166667 -0.0866025 0 0.0333333 0 0 -0.0166667 0.0866025 0 -0.00666667 -0.049282 -0.001 0.0275598 0.01 -0.001 -0.00666667 0.069282 -0.001" face="3 5 4 0 1 2 3 4 1 3 1 0 4 5 2 4 2 1 5 3 0 5 0 2"/>
  </asset>

  <worldbody>
    <geom name="floor" size="0.4 0.4 0.02" pos="0 0.0866025 -0.032" type="plane" contype="0" conaffinity="0" material="floor"/>
    <camera name="overview" quat="0.864763 0.456229 0.0979226 0.185608" pos="0.0837863 -0.154379 0.177955" fovy="40"/>
    <camera name="top" quat="1 0.0005 0 0" pos="-0.00025431 0.0907436 0.270154" fovy="40"/>
    <camera name="side" quat="0.546835 0.448298 0.448298 0.546835" pos="0.233301 0.0645715 0.06623" fovy="40"/>
    <light name="sun" pos="-0.2 -0.16 0.48628" dir="0.293198 0.460739 -0.837708" ambient="0.1 0.1 0.1" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1" type="directional"/>
    <body name="plate_p0" pos="-0.05 0.0288675 0">
      <geom name="geom_p0_0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_0"/>
      <geom name="visual_p0_front_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="held" mesh="plate_mesh_0_front"/>
      <geom name="visual_p0_back_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="held" mesh="plate_mesh_0_back"/>
      <body name="plate_p1" pos="0.1 0 0">
        <joint name="pivot_v1" damping="0.000824668" pos="-0.05 -0.0288675 0"/>
        <geom name="geom_p1_0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_1"/>
        <geom name="visual_p1_front_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_1_front"/>
        <geom name="visual_p1_back_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_1_back"/>
        <body name="plate_p3" pos="-0.0333333 0.057735 0">
          <joint name="crease_D-B" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.000824668" pos="0.0333333 0 0" axis="0.5 0.866025 0" limited="true"/>
          <geom name="geom_p3_0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_3"/>
          <geom name="visual_p3_front_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_3_front"/>
          <geom name="visual_p3_back_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_3_back"/>
        </body>
      </body>
      <body name="plate_p2" pos="0.0333333 0.057735 0">
        <joint name="crease_B-F" solreflimit="0.0005" range="-2.94226 2.94226" damping="0.000824668" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0" limited="true"/>
        <geom name="geom_p2_0" quat="1 0 0 0" type="mesh" group="3" rgba="0.5 0.5 0.5 0" density="700" mesh="plate_mesh_2"/>
        <geom name="visual_p2_front_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="front" mesh="plate_mesh_2_front"/>
        <geom name="visual_p2_back_0" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" density="0" material="back" mesh="plate_mesh_2_back"/>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="plate_p0" body2="plate_p1"/>
    <exclude body1="plate_p0" body2="plate_p2"/>
    <exclude body1="plate_p0" body2="plate_p3"/>
    <exclude body1="plate_p1" body2="plate_p2"/>
    <exclude body1="plate_p1" body2="plate_p3"/>
    <exclude body1="plate_p3" body2="plate_p2"/>
  </contact>

  <equality>
    <connect name="loop_B-E_v1" body1="plate_p2" body2="plate_p3" anchor="0.0166667 -0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_B-E_v5" body1="plate_p2" body2="plate_p3" anchor="0.0166667 0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
  </equality>

  <actuator>
    <general name="drive_pivots" joint="pivot_v1" ctrlrange="-3.14159 3.14159" ctrllimited="true" input="pos" biastype="affine" gainprm="0.957528" biasprm="0 -0.957528"/>
  </actuator>

  <sensor>
    <jointpos joint="crease_B-F" name="q_crease_B-F"/>
    <jointpos joint="crease_D-B" name="q_crease_D-B"/>
    <jointpos joint="pivot_v1" name="q_pivot_v1"/>
  </sensor>

  <keyframe>
    <key name="home" qpos="0.0349066 0.283467 0.283467" ctrl="0.0450437"/>
  </keyframe>
</mujoco>
