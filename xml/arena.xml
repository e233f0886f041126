<!-- The hand's world: a table under the palm, soft light without shadows (software
  rendering spends most of its time on shadows), and the two cameras. -->
<mujoco model="arena">
  <!-- The task sets the step and the solver (dmgait.task.PhysicsOptions). -->
  <option integrator="implicitfast" gravity="0 0 -9.81"/>
  <visual>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.6 0.6 0.6" specular="0.1 0.1 0.1"/>
    <quality shadowsize="0"/>
    <global offwidth="640" offheight="480"/>
  </visual>
  <asset>
    <!-- A light sky, so that videos have no black background. -->
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.65 0.78" rgb2="0.95 0.96 0.98"
             width="128" height="128"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.82 0.8" rgb2="0.72 0.72 0.7"
             width="256" height="256" mark="edge" markrgb="0.6 0.6 0.6"/>
    <material name="table" texture="grid" texrepeat="8 8" texuniform="true"/>
  </asset>
  <worldbody>
    <!-- The table collides with the object only (contype 8 meets its conaffinity 1). -->
    <geom name="table" type="plane" size="0.5 0.5 0.05" pos="0 0 -0.02" material="table"
          contype="8" conaffinity="1"/>
    <light name="key" pos="0.3 -0.3 0.6" dir="-0.5 0.5 -1" castshadow="false"/>
    <camera name="close" pos="0.24 -0.24 0.24" xyaxes="0.707 0.707 0 -0.38 0.38 0.84" fovy="45"/>
    <camera name="top" pos="0 0 0.42" xyaxes="1 0 0 0 1 0" fovy="45"/>
    <!-- Looks at the grasp along -x, from a little above: a turn about x turns in the frame. -->
    <camera name="side" pos="0.3 0 0.2" xyaxes="0 1 0 -0.33 0 0.944" fovy="45"/>
  </worldbody>
</mujoco>
