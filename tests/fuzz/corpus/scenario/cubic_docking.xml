<?xml version="1.0"?>
<!-- Two Symbrion-style cubic robots: "pusher" catches up with the slower
     "partner" from behind, docks its front connector to the partner's back
     connector, and the two drive a curve as one body; an e-puck circles
     nearby. Runs as shipped:
       swarmsim scenarios/cubic_docking.xml --trace docking.csv
       xvfb-run -a swarmsim scenarios/cubic_docking.xml --screenshot docking.png -->
<Scenario>
  <World timeStep="0.01" duration="12" seed="1"/>
  <Map width="1.2" length="1.2" floorColor="0.9 0.9 0.9">
    <Patch minX="-0.05" minY="-0.3" maxX="0.05" maxY="0.3" color="0.2 0.2 0.2"/>
  </Map>
  <Robot type="cubic" name="pusher" x="-0.35" y="0" yaw="0"/>
  <Robot type="cubic" name="partner" x="-0.15" y="0" yaw="0" color="0.3 0.5 0.9"/>
  <Robot type="epuck" name="e0" x="0.3" y="0.3" yaw="0"/>

  <!-- Forward 3 s (catches the partner after ~1.5 s), then a left curve;
       docking is tried from 1.5 s on. -->
  <Controller name="pusherDrive" type="Scripted" robotToControl="pusher">
    <Param name="sequence" value="0:3,3; 3:2,4; 9:0,0"/>
    <Param name="dockAfter" value="1.5"/>
  </Controller>
  <Controller name="partnerDrive" type="Scripted" robotToControl="partner">
    <Param name="sequence" value="0:1,1; 3:2,4; 9:0,0"/>
  </Controller>
  <Controller name="e0Drive" type="Scripted" robotToControl="e0">
    <Param name="left" value="3"/>
    <Param name="right" value="5"/>
  </Controller>
</Scenario>
