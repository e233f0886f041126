<!-- A five-finger, 15-DOF hand for fingertip-only in-hand manipulation.

  The palm faces +z and its frame (site "palm_frame") is the hand frame: z out of
  the palm, x towards finger 0. Five identical fingers stand 72 degrees apart on a
  circle of radius 7 cm. Each finger is a roll joint (about the finger's radial
  axis, tilting it sideways) followed by two flexion joints (curling it towards
  the palm's axis), ending in a sphere fingertip: the only part meant to touch.

  Contact bits: links and palm collide with the object only (contype 2); fingertips
  also collide with each other (contype 4, conaffinity 5); nothing of the hand
  collides with itself otherwise.
-->
<mujoco model="hand">
  <compiler angle="degree" autolimits="true"/>

  <default>
    <default class="hand">
      <joint type="hinge" damping="0.05" armature="0.002"/>
      <geom contype="2" conaffinity="1" condim="3" friction="1 0.005 0.0001"
            density="1000" rgba="0.15 0.15 0.17 1"/>
      <!-- Position servo with the real hand's 0.5 N m torque limit. Its set-point
           range is the joint's (inheritrange): the compiler's degrees convert joint
           ranges but not ctrlrange, so a ctrlrange written in degrees would be read
           in radians and let set-points wind up far past the joint's limits. -->
      <position kp="4" dampratio="1" forcerange="-0.5 0.5" inheritrange="1"/>
      <default class="palm">
        <geom type="cylinder" size="0.085 0.01" pos="0 0 -0.01" rgba="0.3 0.3 0.33 1"/>
      </default>
      <default class="roll">
        <joint axis="1 0 0" range="-25 25"/>
      </default>
      <default class="proximal">
        <joint axis="0 -1 0" range="-30 80"/>
      </default>
      <default class="distal">
        <joint axis="0 -1 0" range="0 95"/>
      </default>
      <default class="base_link">
        <geom type="box" size="0.012 0.012 0.0075" pos="0 0 0.0075"/>
      </default>
      <default class="proximal_link">
        <geom type="capsule" size="0.0095" fromto="0 0 0 0 0 0.055"/>
      </default>
      <default class="distal_link">
        <geom type="capsule" size="0.009" fromto="0 0 0 0 0 0.04"/>
      </default>
      <default class="fingertip">
        <geom type="sphere" size="0.012" pos="0 0 0.04" contype="4" conaffinity="5"
              rgba="0.85 0.45 0.15 1"/>
        <site type="sphere" size="0.002" pos="0 0 0.04" rgba="1 1 1 0"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="palm" childclass="hand">
      <geom name="palm" class="palm"/>
      <site name="palm_frame" size="0.005" rgba="1 1 1 0"/>

      <body name="finger0" pos="0.07 0 0" euler="0 0 0">
        <joint name="finger0_roll" class="roll"/>
        <geom name="finger0_base" class="base_link"/>
        <body name="finger0_proximal" pos="0 0 0.015">
          <joint name="finger0_flex_proximal" class="proximal"/>
          <geom name="finger0_proximal" class="proximal_link"/>
          <body name="finger0_distal" pos="0 0 0.055">
            <joint name="finger0_flex_distal" class="distal"/>
            <geom name="finger0_distal" class="distal_link"/>
            <geom name="finger0_tip" class="fingertip"/>
            <site name="finger0_tip" class="fingertip"/>
          </body>
        </body>
      </body>

      <body name="finger1" pos="0.02163 0.06657 0" euler="0 0 72">
        <joint name="finger1_roll" class="roll"/>
        <geom name="finger1_base" class="base_link"/>
        <body name="finger1_proximal" pos="0 0 0.015">
          <joint name="finger1_flex_proximal" class="proximal"/>
          <geom name="finger1_proximal" class="proximal_link"/>
          <body name="finger1_distal" pos="0 0 0.055">
            <joint name="finger1_flex_distal" class="distal"/>
            <geom name="finger1_distal" class="distal_link"/>
            <geom name="finger1_tip" class="fingertip"/>
            <site name="finger1_tip" class="fingertip"/>
          </body>
        </body>
      </body>

      <body name="finger2" pos="-0.05663 0.04114 0" euler="0 0 144">
        <joint name="finger2_roll" class="roll"/>
        <geom name="finger2_base" class="base_link"/>
        <body name="finger2_proximal" pos="0 0 0.015">
          <joint name="finger2_flex_proximal" class="proximal"/>
          <geom name="finger2_proximal" class="proximal_link"/>
          <body name="finger2_distal" pos="0 0 0.055">
            <joint name="finger2_flex_distal" class="distal"/>
            <geom name="finger2_distal" class="distal_link"/>
            <geom name="finger2_tip" class="fingertip"/>
            <site name="finger2_tip" class="fingertip"/>
          </body>
        </body>
      </body>

      <body name="finger3" pos="-0.05663 -0.04114 0" euler="0 0 216">
        <joint name="finger3_roll" class="roll"/>
        <geom name="finger3_base" class="base_link"/>
        <body name="finger3_proximal" pos="0 0 0.015">
          <joint name="finger3_flex_proximal" class="proximal"/>
          <geom name="finger3_proximal" class="proximal_link"/>
          <body name="finger3_distal" pos="0 0 0.055">
            <joint name="finger3_flex_distal" class="distal"/>
            <geom name="finger3_distal" class="distal_link"/>
            <geom name="finger3_tip" class="fingertip"/>
            <site name="finger3_tip" class="fingertip"/>
          </body>
        </body>
      </body>

      <body name="finger4" pos="0.02163 -0.06657 0" euler="0 0 288">
        <joint name="finger4_roll" class="roll"/>
        <geom name="finger4_base" class="base_link"/>
        <body name="finger4_proximal" pos="0 0 0.015">
          <joint name="finger4_flex_proximal" class="proximal"/>
          <geom name="finger4_proximal" class="proximal_link"/>
          <body name="finger4_distal" pos="0 0 0.055">
            <joint name="finger4_flex_distal" class="distal"/>
            <geom name="finger4_distal" class="distal_link"/>
            <geom name="finger4_tip" class="fingertip"/>
            <site name="finger4_tip" class="fingertip"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="finger0_roll" joint="finger0_roll" class="roll"/>
    <position name="finger0_flex_proximal" joint="finger0_flex_proximal" class="proximal"/>
    <position name="finger0_flex_distal" joint="finger0_flex_distal" class="distal"/>
    <position name="finger1_roll" joint="finger1_roll" class="roll"/>
    <position name="finger1_flex_proximal" joint="finger1_flex_proximal" class="proximal"/>
    <position name="finger1_flex_distal" joint="finger1_flex_distal" class="distal"/>
    <position name="finger2_roll" joint="finger2_roll" class="roll"/>
    <position name="finger2_flex_proximal" joint="finger2_flex_proximal" class="proximal"/>
    <position name="finger2_flex_distal" joint="finger2_flex_distal" class="distal"/>
    <position name="finger3_roll" joint="finger3_roll" class="roll"/>
    <position name="finger3_flex_proximal" joint="finger3_flex_proximal" class="proximal"/>
    <position name="finger3_flex_distal" joint="finger3_flex_distal" class="distal"/>
    <position name="finger4_roll" joint="finger4_roll" class="roll"/>
    <position name="finger4_flex_proximal" joint="finger4_flex_proximal" class="proximal"/>
    <position name="finger4_flex_distal" joint="finger4_flex_distal" class="distal"/>
  </actuator>

  <!-- Touch: every contact of each fingertip, up to three at a time, as MuJoCo
    reports them: normal force first in the contact frame, then the position;
    then each fingertip sphere's centre in the hand frame, which the contact
    normal is derived from. -->
  <sensor>
    <contact name="finger0_touch" geom1="finger0_tip" num="3" data="found force pos" reduce="none"/>
    <contact name="finger1_touch" geom1="finger1_tip" num="3" data="found force pos" reduce="none"/>
    <contact name="finger2_touch" geom1="finger2_tip" num="3" data="found force pos" reduce="none"/>
    <contact name="finger3_touch" geom1="finger3_tip" num="3" data="found force pos" reduce="none"/>
    <contact name="finger4_touch" geom1="finger4_tip" num="3" data="found force pos" reduce="none"/>
    <framepos name="finger0_tip_centre" objtype="site" objname="finger0_tip" reftype="site" refname="palm_frame"/>
    <framepos name="finger1_tip_centre" objtype="site" objname="finger1_tip" reftype="site" refname="palm_frame"/>
    <framepos name="finger2_tip_centre" objtype="site" objname="finger2_tip" reftype="site" refname="palm_frame"/>
    <framepos name="finger3_tip_centre" objtype="site" objname="finger3_tip" reftype="site" refname="palm_frame"/>
    <framepos name="finger4_tip_centre" objtype="site" objname="finger4_tip" reftype="site" refname="palm_frame"/>
  </sensor>
</mujoco>
