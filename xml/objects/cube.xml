<!-- Cube of edge 6 cm. -->
<mujoco model="cube">
  <include file="common.xml"/>
  <worldbody>
    <geom name="cube" class="object" type="box" size="0.03 0.03 0.03"/>
  </worldbody>
</mujoco>
