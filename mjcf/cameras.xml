<!-- overhead: straight down over the table centre, image +x = world +x, the
     whole table in view at 4:3. broadcast: a side view for videos. -->
<mujoco>
  <camera name="overhead" pos="0.815 0 2.0" xyaxes="1 0 0 0 1 0" fovy="40"/>
  <camera name="broadcast" pos="0.8 -2.1 0.95" xyaxes="1 0 0 0 0.8 2" fovy="45"/>
  <light name="sun" pos="0.8 0 3" dir="0 0 -1" directional="true" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1" castshadow="true"/>
</mujoco>
