<!-- Two regulation ping-pong balls: 40 mm, 2.7 g, a thin shell, so the
     inertia is 2/3 m r^2 = 7.2e-7 kg m^2 (not the solid 2/5 m r^2). -->
<mujoco>
  <body name="ball0" pos="0.30 -0.15 0.02">
    <freejoint name="ball0"/>
    <inertial pos="0 0 0" mass="0.0027" diaginertia="7.2e-7 7.2e-7 7.2e-7"/>
    <geom name="ball0" class="ball" size="0.02" solref="0.004 0.5"/>
  </body>
  <body name="ball1" pos="0.30 0.15 0.02">
    <freejoint name="ball1"/>
    <inertial pos="0 0 0" mass="0.0027" diaginertia="7.2e-7 7.2e-7 7.2e-7"/>
    <geom name="ball1" class="ball" size="0.02" solref="0.004 0.5"/>
  </body>
</mujoco>
