<!-- Cylinder of radius 3.2 cm and height 7 cm, its axis along z. -->
<mujoco model="cylinder">
  <include file="common.xml"/>
  <worldbody>
    <geom name="cylinder" class="object" type="cylinder" size="0.032 0.035"/>
  </worldbody>
</mujoco>
