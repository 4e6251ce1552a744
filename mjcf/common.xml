<!-- Shared settings: compiler, physics options, visual settings, defaults. -->
<mujoco>
  <compiler angle="radian" autolimits="true" inertiafromgeom="auto"/>
  <!-- RK4 integrates free flight exactly under constant gravity; air as at
       sea level (ISO 2533: 1.2 kg/m^3, 1.8e-5 Pa s). -->
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81"
          density="1.2" viscosity="1.8e-5" cone="elliptic" impratio="1"/>
  <!-- Room for contacts and constraint rows. The most an episode or a game
       has used: 11 contacts and 66 rows (`RUST_LOG=debug` prints each
       mjData's high-water marks; 80 realistic episodes and 6 ten-cup games);
       running out is an error (Error::SizeExceeded), never dropped contacts.
       MuJoCo 2.2 sizes a dense njmax x njmax matrix in every mjData: at 600
       rows that was 2.9 MB of each of an episode's five. -->
  <size nconmax="100" njmax="200"/>
  <visual>
    <!-- The offscreen buffer holds the frames rendered (640 x 480, the
         camera's and the video's) at 2 x 2 samples a pixel (the renderer's
         SUPERSAMPLING averages them, in place of multisampling); larger
         images (the calibration's 1280 x 960) are rendered in windows of it. -->
    <global offwidth="1280" offheight="960" fovy="45"/>
    <!-- No light casts a shadow (the ring light at the lens leaves none to
         see), so no shadow map: MuJoCo's default 4096^2 depth texture cost
         65 MB of each process. -->
    <quality shadowsize="0" offsamples="0"/>
    <map znear="0.01" zfar="20"/>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.15 0.15 0.15" specular="0.02 0.02 0.02"/>
  </visual>
  <default>
    <!-- Collision masks (contype, conaffinity); a pair collides when one's
         contype shares a bit with the other's conaffinity. Static scene and
         cups (1,0) and the robot (2,0) touch only balls, so the 120 cup walls
         are never tested against the table or floor; a free ball (1,3)
         touches everything; a held ball is switched to (1,1) so the hand that
         holds it cannot push it. -->
    <default class="scene">
      <geom contype="1" conaffinity="0" friction="0.6 0.005 0.0001"/>
    </default>
    <default class="robot">
      <geom contype="2" conaffinity="0" friction="1.0 0.005 0.0001" rgba="0.72 0.74 0.78 1"/>
      <joint damping="0.5" armature="0.1"/>
      <default class="wrist">
        <joint damping="0.1" armature="0.03"/>
      </default>
      <default class="finger">
        <joint damping="0.02" armature="0.0005" range="-0.45 0.9"/>
        <geom rgba="0.15 0.15 0.17 1" friction="1.2 0.01 0.0001"/>
      </default>
    </default>
    <!-- A ball's own contact values (priority 1) apply against the robot,
         the floor and the other ball; the table top, the cups and the
         liquid (classes tabletop, cup, liquid, priority 2) bring their own,
         per ball: contacts_seed.xml, contacts_pingpong.xml. -->
    <default class="ball">
      <geom type="sphere" contype="1" conaffinity="3" condim="6" priority="1"
            friction="0.5 0.005 0.0001" solref="0.004 1" rgba="1 0.82 0.05 1"
            fluidshape="ellipsoid" fluidcoef="0.225 0 1.5 1.0 0"/>
    </default>
  </default>
  <asset>
    <!-- A plain, matte floor. No texture: the first texture a process
         uploads has Mesa's llvmpipe compile the shader that makes its
         mipmaps, 0.1 s of every process (a tenth of a `play`), for a
         checker the robot has no use for. Not reflective: that makes
         MuJoCo draw every geom a second time, mirrored, in every frame
         (4x the cost of a small frame under llvmpipe). -->
    <material name="floor" rgba="0.29 0.3 0.33 1"/>
    <material name="table" rgba="0.1 0.28 0.18 1" specular="0.1" shininess="0.1"/>
    <material name="wood" rgba="0.42 0.3 0.2 1"/>
  </asset>
</mujoco>
