<!-- m3po's walker: the numbers of Gym's walker2d.xml (openai/gym, gym/envs/mujoco/assets/walker2d.xml),
     the model rand_param_envs' Walker2DRandParamsEnv loads, written out here in its global
     coordinates (MuJoCo 2.2.2 still reads coordinate="global" and converts to body frames when
     compiling). Torso and two 3-link legs (thigh, leg, foot) of capsules at density 1000, 6
     actuated hinges; RK4 at 0.002 s. Only what the physics reads is kept: no textures, materials or
     camera. Masses, ranges and frictions: docs/envs.md. -->
<mujoco model="walker2d">
  <compiler angle="degree" coordinate="global" inertiafromgeom="true"/>
  <option integrator="RK4" timestep="0.002"/>
  <default>
    <joint armature="0.01" damping="0.1" limited="true"/>
    <geom conaffinity="0" condim="3" contype="1" density="1000" friction="0.7 0.1 0.1" rgba="0.8 0.6 0.4 1"/>
  </default>
  <worldbody>
    <light pos="0 0 10" dir="0 0 -1" directional="true"/>
    <!-- The floor keeps the default friction 0.7; the robot's 0.9 (1.9 on the left foot) wins the max.
         Drawn 200 x 4 m (Gym's 40 x 40): planes are infinite for collisions. -->
    <geom name="floor" type="plane" pos="0 0 0" size="200 4 40" conaffinity="1" condim="3" rgba="0.8 0.9 0.8 1"/>
    <body name="torso" pos="0 0 1.25">
      <joint name="rootx" type="slide" pos="0 0 0" axis="1 0 0" armature="0" damping="0" limited="false"
             stiffness="0"/>
      <!-- ref 1.25: qpos0 of rootz is the torso's height, so qpos[1] is the height as in Gym's observation. -->
      <joint name="rootz" type="slide" pos="0 0 0" axis="0 0 1" ref="1.25" armature="0" damping="0"
             limited="false" stiffness="0"/>
      <joint name="rooty" type="hinge" pos="0 0 1.25" axis="0 1 0" armature="0" damping="0" limited="false"
             stiffness="0"/>
      <geom name="torso_geom" type="capsule" fromto="0 0 1.45 0 0 1.05" size="0.05" friction="0.9"/>
      <body name="thigh" pos="0 0 1.05">
        <joint name="thigh_joint" type="hinge" pos="0 0 1.05" axis="0 -1 0" range="-150 0"/>
        <geom name="thigh_geom" type="capsule" fromto="0 0 1.05 0 0 0.6" size="0.05" friction="0.9"/>
        <body name="leg" pos="0 0 0.35">
          <joint name="leg_joint" type="hinge" pos="0 0 0.6" axis="0 -1 0" range="-150 0"/>
          <geom name="leg_geom" type="capsule" fromto="0 0 0.6 0 0 0.1" size="0.04" friction="0.9"/>
          <body name="foot" pos="0.2 0 0">
            <joint name="foot_joint" type="hinge" pos="0 0 0.1" axis="0 -1 0" range="-45 45"/>
            <geom name="foot_geom" type="capsule" fromto="0 0 0.1 0.2 0 0.1" size="0.06" friction="0.9"/>
          </body>
        </body>
      </body>
      <body name="thigh_left" pos="0 0 1.05">
        <joint name="thigh_left_joint" type="hinge" pos="0 0 1.05" axis="0 -1 0" range="-150 0"/>
        <geom name="thigh_left_geom" type="capsule" fromto="0 0 1.05 0 0 0.6" size="0.05" friction="0.9"
              rgba="0.7 0.3 0.6 1"/>
        <body name="leg_left" pos="0 0 0.35">
          <joint name="leg_left_joint" type="hinge" pos="0 0 0.6" axis="0 -1 0" range="-150 0"/>
          <geom name="leg_left_geom" type="capsule" fromto="0 0 0.6 0 0 0.1" size="0.04" friction="0.9"
                rgba="0.7 0.3 0.6 1"/>
          <body name="foot_left" pos="0.2 0 0">
            <joint name="foot_left_joint" type="hinge" pos="0 0 0.1" axis="0 -1 0" range="-45 45"/>
            <geom name="foot_left_geom" type="capsule" fromto="0 0 0.1 0.2 0 0.1" size="0.06" friction="1.9"
                  rgba="0.7 0.3 0.6 1"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="thigh_joint" ctrllimited="true" ctrlrange="-1 1" gear="100"/>
    <motor joint="leg_joint" ctrllimited="true" ctrlrange="-1 1" gear="100"/>
    <motor joint="foot_joint" ctrllimited="true" ctrlrange="-1 1" gear="100"/>
    <motor joint="thigh_left_joint" ctrllimited="true" ctrlrange="-1 1" gear="100"/>
    <motor joint="leg_left_joint" ctrllimited="true" ctrlrange="-1 1" gear="100"/>
    <motor joint="foot_left_joint" ctrllimited="true" ctrlrange="-1 1" gear="100"/>
  </actuator>
</mujoco>
