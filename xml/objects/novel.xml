<!-- The template of the novel shapes (dmgait.objects.NOVEL): the shared object defaults,
  and a geom (and mesh) that dmgait.objects adds from each shape's parameters. -->
<mujoco model="novel">
  <include file="common.xml"/>
  <worldbody/>
</mujoco>
