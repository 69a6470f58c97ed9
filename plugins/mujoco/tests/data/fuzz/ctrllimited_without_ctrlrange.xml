<mujoco model="joints">
  <compiler angle="radian" eulerseq="XYZ" autolimits="true"/>
  <default>
    <joint damping="1" axis="1 0 0"/>
    <default class="leg"><joint range="-1 1"/><geom type="capsule" size="0.02 0.1"/></default>
  </default>
  <worldbody>
    <body name="torso" pos="0 0 1" euler="0.1 0.2 0.3">
      <freejoint name="root"/>
      <geom type="box" size="0.1 0.1 0.2"/>
      <site name="a" pos="0 0.05 0"/>
      <body name="thigh" childclass="leg" pos="0 0 -0.2" xyaxes="1 0 0 0 0 1">
        <joint name="hip" type="ball" pos="0 0 0.01" range="0 1.2"/>
       eulerseq="mto="0 0 0 0 0 -0.4"/>
        <site name="b" pos="0.03 0 -0.2"/>
        <body name="shank" pos="0 0 -0.4" zaxis="0 1 1">
          <joint name="knee" axis="0 1 0" pos="0 0 0.02"/>
          <joint name="knee_slide" type="slide" axis="0 0 1" range="0 0.01"/>
          <geom name="kneecyl" type="cylinder" size="0.03 0.02"/>
          <geom type="ellipsoid" size="5.03 0.04 0.05" density="1100"/>
          <site name="side" pos="0.1 0 0"/>
          <site name="c" pos="0.02 0 -0.1"/>
        </body>
      </body>
    </body>
  </worldbody>
  <tendon>
    <spatial name="t1"><site site="a"/><site site="b"/></spatial>
    <spatial name="t2"><site site="b"/><geom geom="kneecyl" sidesite="side"/><site site="c"/></spatial>
    <fixed name="f"><joint joint="knee" coef="1"/></fixed>
  </tendon>
  <actuator>
    <muscle name="m1" tendon="t1" force="100" lengthrange="0.1 0.3"/>
    <general name="m2" tendon="t2" dyntype="muscle" gaintype="muscle" biastype="muscle" gainprm="0.75 1.05 200 200" lengthrange="0.2 0.4"/>
    <motor name="kneemotor" joint="knee" gear="50" ctrllimited="true" btrlrange="-1 1"/>
  </actuator>
  <equality><joint joint1="knee_slide" joint2="knee" polycoef="0 0.01 0 0 0"/></equality>
</mujoco>
