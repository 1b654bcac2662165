<mujoco model="16-plate_mechanism_pattern_0_symmetric_drive">
  <compiler angle="radian"/>

  <option timestep="0.00025" integrator="RK4"/>

  <size nkey="1"/>

  <statistic extent="0.4" center="0 0.11547 0"/>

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
    <mesh name="plate_mesh_4" vertex="0.0166667 -0.0866025 0.001 0.0166667 0.0866025 0.001 -0.0333333 0 0.001 0.0166667 -0.0866025 -0.001 0.0166667 0.0866025 -0.001 -0.0333333 0 -0.001" face="0 1 2 3 5 4 0 3 4 0 4 1 1 4 5 1 5 2 2 5 3 2 3 0"/>
    <mesh name="plate_mesh_5" vertex="-0.0166667 -0.0866025 0.001 0.0333333 0 0.001 -0.0166667 0.0866025 0.001 -0.0166667 -0.0866025 -0.001 0.0333333 0 -0.001 -0.0166667 0.0866025 -0.001" face="0 1 2 3 5 4 0 3 4 0 4 1 1 4 5 1 5 2 2 5 3 2 3 0"/>
  </asset>

  <worldbody>
    <camera name="overview" quat="0.861578 0.464048 0.0975767 0.181166" pos="0.22 -0.344115 0.36"/>
    <camera name="top" pos="0 0.155885 0.76"/>
    <camera name="side" quat="0.545635 0.449758 0.449758 0.545635" pos="0.72 0.155885 0.14"/>
    <light name="sun" castshadow="false" pos="0 0 1.2" dir="0 0.287348 -0.957826" diffuse="0.8 0.8 0.8" type="directional"/>
    <body name="plate_0.1-0.2-1.1" pos="-0.05 0.0288675 0">
      <joint name="gauge_0.2" ref="0.523599" damping="0.00190449" pos="0.05 -0.0288675 0"/>
      <geom name="geom_0.1-0.2-1.1" quat="1 0 0 0" type="mesh" density="700" material="card_base" mesh="plate_mesh_0"/>
      <body name="plate_0.0-0.1-1.0" pos="-0.1 0 0">
        <joint name="pivot_0.1" range="0 1.0472" ref="1.0472" damping="0.00190449" pos="0.05 -0.0288675 0" limited="true"/>
        <geom name="geom_0.0-0.1-1.0" quat="1 0 0 0" type="mesh" density="700" material="card_base" mesh="plate_mesh_0"/>
        <body name="plate_0.1-2.0-1.0" pos="0.0333333 0.057735 0">
          <joint name="crease_0.1-1.0" damping="0.00190449" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0"/>
          <geom name="geom_0.1-2.0-1.0" quat="1 0 0 0" type="mesh" density="700" material="card" mesh="plate_mesh_3"/>
        </body>
      </body>
      <body name="plate_0.2-0.3-1.2" pos="0.1 0 0">
        <joint name="pivot_0.2" range="0 1.0472" ref="1.0472" damping="0.00190449" pos="-0.05 -0.0288675 0" axis="0 0 -1" limited="true"/>
        <geom name="geom_0.2-0.3-1.2" quat="1 0 0 0" type="mesh" density="700" material="card_base" mesh="plate_mesh_1"/>
        <body name="plate_0.3-0.4-1.3" pos="0.1 0 0">
          <joint name="pivot_0.3" range="0 1.0472" ref="1.0472" damping="0.00190449" pos="-0.05 -0.0288675 0" axis="0 0 -1" limited="true"/>
          <geom name="geom_0.3-0.4-1.3" quat="1 0 0 0" type="mesh" density="700" material="card_base" mesh="plate_mesh_0"/>
          <body name="plate_0.3-1.3-2.2" pos="-0.0333333 0.057735 0">
            <joint name="crease_1.3-0.3" damping="0.00190449" pos="0.0333333 0 0" axis="0.5 0.866025 0"/>
            <geom name="geom_0.3-1.3-2.2" quat="1 0 0 0" type="mesh" density="700" material="card" mesh="plate_mesh_2"/>
          </body>
        </body>
        <body name="plate_0.2-1.2-2.1" pos="-0.0333333 0.057735 0">
          <joint name="crease_1.2-0.2" damping="0.00190449" pos="0.0333333 0 0" axis="0.5 0.866025 0"/>
          <geom name="geom_0.2-1.2-2.1" quat="1 0 0 0" type="mesh" density="700" material="card" mesh="plate_mesh_2"/>
          <body name="plate_1.2-3.1-2.1" pos="0.0166667 0.0866025 0">
            <joint name="crease_1.2-2.1" damping="0.00190449" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0"/>
            <geom name="geom_1.2-3.1-2.1" quat="1 0 0 0" type="mesh" density="700" material="card" mesh="plate_mesh_3"/>
            <body name="plate_2.1-3.1-4.0" pos="-0.0166667 0.0866025 0">
              <joint name="crease_3.1-2.1" damping="0.00190449" pos="0.0333333 0 0" axis="0.5 0.866025 0"/>
              <geom name="geom_2.1-3.1-4.0" quat="1 0 0 0" type="mesh" density="700" material="card" mesh="plate_mesh_5"/>
            </body>
          </body>
        </body>
        <body name="plate_0.3-2.2-1.2" pos="0.0333333 0.057735 0">
          <joint name="crease_0.3-1.2" damping="0.00190449" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0"/>
          <geom name="geom_0.3-2.2-1.2" quat="1 0 0 0" type="mesh" density="700" material="card" mesh="plate_mesh_3"/>
          <body name="plate_1.2-2.2-3.1" pos="-0.0166667 0.0866025 0">
            <joint name="crease_2.2-1.2" damping="0.00190449" pos="0.0333333 0 0" axis="0.5 0.866025 0"/>
            <geom name="geom_1.2-2.2-3.1" quat="1 0 0 0" type="mesh" density="700" material="card" mesh="plate_mesh_2"/>
          </body>
        </body>
      </body>
      <body name="plate_0.1-1.1-2.0" pos="-0.0333333 0.057735 0">
        <joint name="crease_1.1-0.1" damping="0.00190449" pos="0.0333333 0 0" axis="0.5 0.866025 0"/>
        <geom name="geom_0.1-1.1-2.0" quat="1 0 0 0" type="mesh" density="700" material="card" mesh="plate_mesh_2"/>
        <body name="plate_1.1-3.0-2.0" pos="0.0166667 0.0866025 0">
          <joint name="crease_1.1-2.0" damping="0.00190449" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0"/>
          <geom name="geom_1.1-3.0-2.0" quat="1 0 0 0" type="mesh" density="700" material="card" mesh="plate_mesh_3"/>
        </body>
      </body>
      <body name="plate_0.2-2.1-1.1" pos="0.0333333 0.057735 0">
        <joint name="crease_0.2-1.1" damping="0.00190449" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0"/>
        <geom name="geom_0.2-2.1-1.1" quat="1 0 0 0" type="mesh" density="700" material="card" mesh="plate_mesh_3"/>
        <body name="plate_1.1-2.1-3.0" pos="-0.0166667 0.0866025 0">
          <joint name="crease_2.1-1.1" damping="0.00190449" pos="0.0333333 0 0" axis="0.5 0.866025 0"/>
          <geom name="geom_1.1-2.1-3.0" quat="1 0 0 0" type="mesh" density="700" material="card" mesh="plate_mesh_2"/>
          <body name="plate_2.1-4.0-3.0" pos="0.0166667 0.0866025 0">
            <joint name="crease_2.1-3.0" damping="0.00190449" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0"/>
            <geom name="geom_2.1-4.0-3.0" quat="1 0 0 0" type="mesh" density="700" material="card" mesh="plate_mesh_4"/>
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
    <general name="drive" joint="pivot_0.1" ctrlrange="0.380251 1.0472" ctrllimited="true" input="pos" biastype="affine" gainprm="110.646" biasprm="0 -110.646 -3.52196"/>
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
    <key name="home" qpos="0.506145 1.01229 0.283467 1.01229 1.01229 0.283467 0.283467 0.674407 0.853093 0.283467 0.674407 0.283467 0.674407 0.283467 0.674407 0.853093" ctrl="1.01229"/>
  </keyframe>
</mujoco>
