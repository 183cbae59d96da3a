<!-- m3po's halfcheetah-pier: the numbers of Learning to Adapt's half-cheetah on blocks
     (iclavera/learning_to_adapt, learning_to_adapt/envs/assets/half_cheetah_blocks.xml). Eight boxes
     float on sprung vertical slides over "water" (a plane that touches nothing), the cheetah of
     half_cheetah.xml runs over them, and settotalmass scales cheetah and blocks together to 14 kg:
     every density and mass below is before that scaling. The blocks come first, as there, so the
     block slides are qpos[0:8] and the cheetah's rootx is qpos[8]. Block damping (and, by default,
     friction) is set per episode by the env (docs/envs.md). -->
<mujoco model="half_cheetah_pier">
  <compiler angle="radian" inertiafromgeom="true" settotalmass="14"/>
  <!-- MuJoCo's default integrator (Euler), as L2A's file. -->
  <option timestep="0.01" gravity="0 0 -9.81"/>
  <default>
    <joint limited="true" damping="0.01" armature="0.1" stiffness="8" solreflimit="0.02 1"
           solimplimit="0 0.8 0.03"/>
    <geom contype="1" conaffinity="0" condim="3" friction="0.4 0.1 0.1" solimp="0.0 0.8 0.01" solref="0.02 1"
          rgba="0.8 0.6 0.4 1"/>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
    <!-- A block: 10 kg before scaling, on a slide of +-0.15 m with a 150 N/m spring relaxed at 0.
         Priority 1 makes a block's friction (randomised by the env) decide its contacts; at the
         loaded 0.4, which the cheetah shares, contacts are what they are without it. -->
    <default class="block">
      <joint type="slide" axis="0 0 1" range="-0.15 0.15" stiffness="150" springref="0"/>
      <geom type="box" contype="1" conaffinity="1" condim="3" mass="10" priority="1" rgba="0.64 0.5 0.3 1"/>
    </default>
  </default>
  <worldbody>
    <light pos="0 0 10" dir="0 0 -1" directional="true"/>
    <geom name="water" type="plane" pos="0 0 -0.1" size="40 40 40" contype="0" conaffinity="0" condim="3"
          rgba="0.09 0.67 0.99 1"/>
    <!-- Block half-sizes 5.999 (the back one), 1.999 (the six 4 m blocks) and 19.999 m (the front one)
         along x, 0.99 m along y, 0.05 m thick, 2 mm apart: the pier spans x = -14 to 62 m. -->
    <body name="block0" pos="-8 0 0.05">
      <joint name="block0" class="block"/>
      <geom name="block0" class="block" size="5.999 0.99 0.05"/>
    </body>
    <body name="block1" pos="0 0 0.05">
      <joint name="block1" class="block"/>
      <geom name="block1" class="block" size="1.999 0.99 0.05"/>
    </body>
    <body name="block2" pos="4 0 0.05">
      <joint name="block2" class="block"/>
      <geom name="block2" class="block" size="1.999 0.99 0.05"/>
    </body>
    <body name="block3" pos="8 0 0.05">
      <joint name="block3" class="block"/>
      <geom name="block3" class="block" size="1.999 0.99 0.05"/>
    </body>
    <body name="block4" pos="12 0 0.05">
      <joint name="block4" class="block"/>
      <geom name="block4" class="block" size="1.999 0.99 0.05"/>
    </body>
    <body name="block5" pos="16 0 0.05">
      <joint name="block5" class="block"/>
      <geom name="block5" class="block" size="1.999 0.99 0.05"/>
    </body>
    <body name="block6" pos="20 0 0.05">
      <joint name="block6" class="block"/>
      <geom name="block6" class="block" size="1.999 0.99 0.05"/>
    </body>
    <body name="block7" pos="42 0 0.05">
      <joint name="block7" class="block"/>
      <geom name="block7" class="block" size="19.999 0.99 0.05"/>
    </body>
    <body name="torso" pos="0 0 0.7">
      <joint name="rootx" type="slide" axis="1 0 0" limited="false" armature="0" damping="0" stiffness="0"/>
      <joint name="rootz" type="slide" axis="0 0 1" limited="false" armature="0" damping="0" stiffness="0"/>
      <joint name="rooty" type="hinge" axis="0 1 0" limited="false" armature="0" damping="0" stiffness="0"/>
      <geom name="torso" type="capsule" fromto="-0.5 0 0 0.5 0 0" size="0.046"/>
      <geom name="head" type="capsule" pos="0.6 0 0.1" axisangle="0 1 0 0.87" size="0.046 0.15"/>
      <body name="bthigh" pos="-0.5 0 0">
        <joint name="bthigh" type="hinge" axis="0 1 0" range="-0.52 1.05" stiffness="240" damping="6"/>
        <geom name="bthigh" type="capsule" pos="0.1 0 -0.13" axisangle="0 1 0 -3.8" size="0.046 0.145"/>
        <body name="bshin" pos="0.16 0 -0.25">
          <joint name="bshin" type="hinge" axis="0 1 0" range="-0.785 0.785" stiffness="180" damping="4.5"/>
          <geom name="bshin" type="capsule" pos="-0.14 0 -0.07" axisangle="0 1 0 -2.03" size="0.046 0.15"
                rgba="0.9 0.6 0.6 1"/>
          <body name="bfoot" pos="-0.28 0 -0.14">
            <joint name="bfoot" type="hinge" axis="0 1 0" range="-0.4 0.785" stiffness="120" damping="3"/>
            <geom name="bfoot" type="capsule" pos="0.03 0 -0.097" axisangle="0 1 0 -0.27" size="0.046 0.094"
                  rgba="0.9 0.6 0.6 1"/>
          </body>
        </body>
      </body>
      <body name="fthigh" pos="0.5 0 0">
        <joint name="fthigh" type="hinge" axis="0 1 0" range="-1 0.7" stiffness="180" damping="4.5"/>
        <geom name="fthigh" type="capsule" pos="-0.07 0 -0.12" axisangle="0 1 0 0.52" size="0.046 0.133"/>
        <body name="fshin" pos="-0.14 0 -0.24">
          <joint name="fshin" type="hinge" axis="0 1 0" range="-1.2 0.87" stiffness="120" damping="3"/>
          <geom name="fshin" type="capsule" pos="0.065 0 -0.09" axisangle="0 1 0 -0.6" size="0.046 0.106"
                rgba="0.9 0.6 0.6 1"/>
          <body name="ffoot" pos="0.13 0 -0.18">
            <joint name="ffoot" type="hinge" axis="0 1 0" range="-0.5 0.5" stiffness="60" damping="1.5"/>
            <geom name="ffoot" type="capsule" pos="0.045 0 -0.07" axisangle="0 1 0 -0.6" size="0.046 0.07"
                  rgba="0.9 0.6 0.6 1"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="bthigh" joint="bthigh" gear="120"/>
    <motor name="bshin" joint="bshin" gear="90"/>
    <motor name="bfoot" joint="bfoot" gear="60"/>
    <motor name="fthigh" joint="fthigh" gear="120"/>
    <motor name="fshin" joint="fshin" gear="60"/>
    <motor name="ffoot" joint="ffoot" gear="30"/>
  </actuator>
</mujoco>
