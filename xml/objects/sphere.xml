<!-- Sphere of radius 3.5 cm. -->
<mujoco model="sphere">
  <include file="common.xml"/>
  <worldbody>
    <geom name="sphere" class="object" type="sphere" size="0.035"/>
  </worldbody>
</mujoco>
