<?xml version="1.0"?>
<!-- A walled 1 m x 1 m arena with three e-pucks on built-in scripted
     controllers, a few obstacles and a dark floor patch. Runs as shipped:
       swarmsim scenarios/epuck_arena.xml
       xvfb-run -a swarmsim scenarios/epuck_arena.xml --screenshot arena.png -->
<Scenario>
  <World timeStep="0.01" duration="30" seed="7"/>
  <Map width="1.0" length="1.0" floorColor="0.85 0.85 0.85" wallHeight="0.08" wallColor="brown">
    <Box name="block" x="0.25" y="0.2" sx="0.12" sy="0.06" sz="0.06" yaw="30" color="blue"/>
    <Cylinder name="pillar" x="-0.25" y="-0.2" radius="0.04" height="0.08" color="red"/>
    <Sphere name="ball" x="-0.2" y="0.25" radius="0.02" color="purple" mass="0.01"/>
    <Patch minX="0.1" minY="-0.4" maxX="0.4" maxY="-0.1" color="0.1 0.1 0.1"/>
  </Map>

  <!-- Straight ahead toward the east wall. -->
  <Robot type="epuck" name="r0" x="-0.3" y="0.0" yaw="0">
    <Sensor type="infrared" name="ir"/>
    <Sensor type="camera" name="camera" pixels="32" fov="48"/>
    <Sensor type="ground" name="ground"/>
  </Robot>
  <!-- A circle. -->
  <Robot type="epuck" name="r1" x="0.0" y="0.3" yaw="90" color="orange"/>
  <!-- Forward, turn on the spot, forward again, repeatedly. -->
  <Robot type="epuck" name="r2" x="0.2" y="-0.25" yaw="180" color="cyan"/>

  <Controller name="c0" type="Scripted" robotToControl="r0">
    <Param name="left" value="4"/>
    <Param name="right" value="4"/>
  </Controller>
  <Controller name="c1" type="Scripted" robotToControl="r1">
    <Param name="left" value="2"/>
    <Param name="right" value="4"/>
  </Controller>
  <Controller name="c2" type="Scripted" robotToControl="r2">
    <Param name="sequence" value="0:5,5; 2:-3,3; 3:5,5; 6:3,-3; 7:5,5; 10:0,0"/>
  </Controller>
</Scenario>
