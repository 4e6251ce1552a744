<!-- Two balls as in the seed: 0.05 m across, 0.06545 kg (a solid sphere).
     Placement is overwritten by the seeded generator at episode start. -->
<mujoco>
  <body name="ball0" pos="0.30 -0.15 0.025">
    <freejoint name="ball0"/>
    <geom name="ball0" class="ball" size="0.025" mass="0.06545"/>
  </body>
  <body name="ball1" pos="0.30 0.15 0.025">
    <freejoint name="ball1"/>
    <geom name="ball1" class="ball" size="0.025" mass="0.06545"/>
  </body>
</mujoco>
