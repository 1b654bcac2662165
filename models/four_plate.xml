<mujoco model="4-plate_mechanism_pattern_0_symmetric_drive">
  <compiler angle="radian"/>

  <option timestep="0.00025" integrator="RK4"/>

  <size nkey="1"/>

  <statistic extent="0.2" center="0 0.057735 0"/>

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
    <mesh name="plate_mesh_2" vertex="0.0166667 -0.0866025 0.001 0.0166667 0.0866025 0.001 -0.0333333 0 0.001 0.0166667 -0.0866025 -0.001 0.0166667 0.0866025 -0.001 -0.0333333 0 -0.001" face="0 1 2 3 5 4 0 3 4 0 4 1 1 4 5 1 5 2 2 5 3 2 3 0"/>
    <mesh name="plate_mesh_3" vertex="-0.0166667 -0.0866025 0.001 0.0333333 0 0.001 -0.0166667 0.0866025 0.001 -0.0166667 -0.0866025 -0.001 0.0333333 0 -0.001 -0.0166667 0.0866025 -0.001" face="0 1 2 3 5 4 0 3 4 0 4 1 1 4 5 1 5 2 2 5 3 2 3 0"/>
  </asset>

  <worldbody>
    <camera name="overview" quat="0.861578 0.464048 0.0975767 0.181166" pos="0.11 -0.172058 0.18"/>
    <camera name="top" pos="0 0.0779423 0.38"/>
    <camera name="side" quat="0.545635 0.449758 0.449758 0.545635" pos="0.36 0.0779423 0.07"/>
    <light name="sun" castshadow="false" pos="0 0 0.6" dir="0 0.287348 -0.957826" diffuse="0.8 0.8 0.8" type="directional"/>
    <body name="plate_ABF" pos="-0.05 0.0288675 0">
      <joint name="gauge_B" ref="0.523599" damping="0.00190449" pos="0.05 -0.0288675 0"/>
      <geom name="geom_ABF" quat="1 0 0 0" type="mesh" density="700" material="card_base" mesh="plate_mesh_0"/>
      <body name="plate_BCD" pos="0.1 0 0">
        <joint name="pivot_B" range="0 1.0472" ref="1.0472" damping="0.00190449" pos="-0.05 -0.0288675 0" axis="0 0 -1" limited="true"/>
        <geom name="geom_BCD" quat="1 0 0 0" type="mesh" density="700" material="card_base" mesh="plate_mesh_1"/>
        <body name="plate_BDE" pos="-0.0333333 0.057735 0">
          <joint name="crease_D-B" damping="0.00190449" pos="0.0333333 0 0" axis="0.5 0.866025 0"/>
          <geom name="geom_BDE" quat="1 0 0 0" type="mesh" density="700" material="card" mesh="plate_mesh_3"/>
        </body>
      </body>
      <body name="plate_BEF" pos="0.0333333 0.057735 0">
        <joint name="crease_B-F" damping="0.00190449" pos="0.0166667 -0.0866025 0" axis="0.5 -0.866025 0"/>
        <geom name="geom_BEF" quat="1 0 0 0" type="mesh" density="700" material="card" mesh="plate_mesh_2"/>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="plate_ABF" body2="plate_BCD"/>
    <exclude body1="plate_ABF" body2="plate_BEF"/>
    <exclude body1="plate_ABF" body2="plate_BDE"/>
    <exclude body1="plate_BCD" body2="plate_BEF"/>
    <exclude body1="plate_BCD" body2="plate_BDE"/>
    <exclude body1="plate_BDE" body2="plate_BEF"/>
  </contact>

  <equality>
    <connect name="loop_B-E_B" body1="plate_BEF" body2="plate_BDE" anchor="0.0166667 -0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <connect name="loop_B-E_E" body1="plate_BEF" body2="plate_BDE" anchor="0.0166667 0.0866025 0" solref="0.0005" solimp="0.9999 0.9999"/>
    <joint name="gauge_B" joint1="gauge_B" joint2="pivot_B" polycoef="0 0.5 0 0 0" solref="0.0005" solimp="0.9999 0.9999"/>
  </equality>

  <actuator>
    <general name="drive" joint="pivot_B" ctrlrange="0 1.0472" ctrllimited="true" input="pos" biastype="affine" gainprm="0.982537" biasprm="0 -0.982537 -0.0312751"/>
  </actuator>

  <sensor>
    <jointpos joint="pivot_B" name="q_pivot_B"/>
    <jointpos joint="crease_B-F" name="q_crease_B-F"/>
    <jointpos joint="crease_D-B" name="q_crease_D-B"/>
    <jointpos joint="gauge_B" name="q_gauge_B"/>
  </sensor>

  <keyframe>
    <key name="home" qpos="0.506145 1.01229 0.283467 0.283467" ctrl="1.01229"/>
  </keyframe>
</mujoco>
