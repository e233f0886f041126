<!-- Regular icosahedron of circumradius 4.2 cm: the 12 vertices (0, ±1, ±φ) and their
  cyclic permutations, scaled; MuJoCo collides with their exact convex hull. -->
<mujoco model="icosahedron">
  <include file="common.xml"/>
  <asset>
    <mesh name="icosahedron"
          vertex="0.00000 -0.02208 -0.03573  -0.02208 -0.03573 0.00000  -0.03573 0.00000 -0.02208
                  0.00000 -0.02208 0.03573  -0.02208 0.03573 0.00000  0.03573 0.00000 -0.02208
                  0.00000 0.02208 -0.03573  0.02208 -0.03573 0.00000  -0.03573 0.00000 0.02208
                  0.00000 0.02208 0.03573  0.02208 0.03573 0.00000  0.03573 0.00000 0.02208"/>
  </asset>
  <worldbody>
    <geom name="icosahedron" class="object" type="mesh" mesh="icosahedron"/>
  </worldbody>
</mujoco>
