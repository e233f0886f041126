<!-- Regular dodecahedron of circumradius 4.2 cm: the 20 vertices (±1, ±1, ±1) and
  (0, ±1/φ, ±φ) with its cyclic permutations, scaled; MuJoCo collides with their exact
  convex hull. -->
<mujoco model="dodecahedron">
  <include file="common.xml"/>
  <asset>
    <mesh name="dodecahedron"
          vertex="-0.02425 -0.02425 -0.02425  -0.02425 -0.02425 0.02425  -0.02425 0.02425 -0.02425
                  -0.02425 0.02425 0.02425  0.02425 -0.02425 -0.02425  0.02425 -0.02425 0.02425
                  0.02425 0.02425 -0.02425  0.02425 0.02425 0.02425  0.00000 -0.01499 -0.03924
                  -0.01499 -0.03924 0.00000  -0.03924 0.00000 -0.01499  0.00000 -0.01499 0.03924
                  -0.01499 0.03924 0.00000  0.03924 0.00000 -0.01499  0.00000 0.01499 -0.03924
                  0.01499 -0.03924 0.00000  -0.03924 0.00000 0.01499  0.00000 0.01499 0.03924
                  0.01499 0.03924 0.00000  0.03924 0.00000 0.01499"/>
  </asset>
  <worldbody>
    <geom name="dodecahedron" class="object" type="mesh" mesh="dodecahedron"/>
  </worldbody>
</mujoco>
