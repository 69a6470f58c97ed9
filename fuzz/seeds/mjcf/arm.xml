<mujoco model="arm">
  <compiler angle="degree"/>
  <worldbody>
    <body name="upper" pos="0 0 1">
      <inertial pos="0 0 -0.15" mass="2" diaginertia="0.02 0.02 0.002"/>
      <site name="origin" pos="0.03 0 -0.05"/>
      <body name="fore" pos="0 0 -0.3">
        <joint name="elbow" axis="0 1 0" range="0 150"/>
        <inertial pos="0 0 -0.12" mass="1" diaginertia="0.01 0.01 0.001"/>
        <geom name="condyle" type="cylinder" size="0.02 0.03" quat="0.7071068 0.7071068 0 0"/>
        <site name="condyle_side" pos="0.05 0 0"/>
        <site name="insertion" pos="0.02 0 -0.05"/>
      </body>
    </body>
  </worldbody>
  <tendon>
    <spatial name="biceps_path">
      <site site="origin"/>
      <geom geom="condyle" sidesite="condyle_side"/>
      <site site="insertion"/>
    </spatial>
  </tendon>
  <actuator>
    <muscle name="biceps" tendon="biceps_path" force="300" lengthrange="0.2 0.3"/>
  </actuator>
</mujoco>
