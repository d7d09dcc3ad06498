<Scenario>
  <World timeStep="0.005" duration="2" seed="18446744073709551615" gravity="-1" solverIterations="5"/>
  <Map width="0.5" length="0.8" walls="false">
    <Patch minX="0" minY="0" maxX="0.1" maxY="0.1" color="1 0 0"/>
    <Box name="b" x="0.1" y="0.1" sx="0.05" sy="0.05" sz="0.05" mass="0.1" solid="false"/>
    <Cylinder x="-0.1" y="0.2" radius="0.02" height="0.05"/>
    <Sphere x="0.2" y="-0.2" radius="0.01"/>
  </Map>
  <Robot type="epuck" name="a" x="0" y="0" yaw="1.5"/>
  <Plugin name="libann.so"><Param name="food" value="3"/></Plugin>
  <Controller name="c" type="Scripted" robotToControl="a"><Param name="left" value="-1"/></Controller>
</Scenario>
