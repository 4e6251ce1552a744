<!-- overhead: straight down over the table centre, image +x = world +x, the
     whole table in view at 4:3. broadcast: a side view for videos. -->
<mujoco>
  <camera name="overhead" pos="0.815 0 2.0" xyaxes="1 0 0 0 1 0" fovy="40"/>
  <camera name="broadcast" pos="0.8 -2.1 0.95" xyaxes="1 0 0 0 0.8 2" fovy="45"/>
  <!-- A ring light at the overhead camera's lens: every ball is lit along
       its line of sight, so its image is shaded symmetrically and the
       silhouette centroid is not pulled to one side. -->
  <light name="ring" pos="0.815 0 2.0" dir="0 0 -1" directional="false" cutoff="85" exponent="0"
         attenuation="1 0 0" diffuse="0.7 0.7 0.7" specular="0.05 0.05 0.05" castshadow="false"/>
</mujoco>
