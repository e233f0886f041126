<!-- Defaults shared by every manipulated object: 0.1 kg (about 1 N, as in the paper),
  rubber-like friction, the contact bits that touch the hand and the table, and a
  geom group of their own (2) that ray casts pick out. The checkered material
  only shows, in videos, how far a round object has turned. -->
<mujoco>
  <asset>
    <texture name="object" type="cube" builtin="checker" rgb1="0.35 0.6 0.85" rgb2="0.9 0.9 0.92"
             width="64" height="64"/>
    <material name="object" texture="object"/>
  </asset>
  <default>
    <default class="object">
      <geom group="2" mass="0.1" contype="1" conaffinity="1" condim="3" friction="1 0.005 0.0001"
            material="object"/>
    </default>
  </default>
</mujoco>
