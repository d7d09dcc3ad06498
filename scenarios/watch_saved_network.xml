<?xml version="1.0"?>
<!-- Watch a saved controller: evolution off. The e-puck of wall_following.xml
     drives with the network saved in nets/wall_follower.dot: the best network
     of a wall_following.xml run with algorithm one-neat, seed 1, 1800 s
     (docs/results/simulation.md; copied from its follower/best.dot). It
     follows the outer wall counter-clockwise, wall on its right, and scores
     about 0.29-0.30 per evaluation.
     Its 20 s evaluations are still scored and logged (phase "watch"), so the
     saved controller's fitness can be compared with the run it came from.
     To continue evolving from it instead, set evolve to true: the network
     seeds GNARL's first population. Runs as shipped:
       swarmsim scenarios/watch_saved_network.xml --seconds 60 --output runs/watch
       swarmsim scenarios/watch_saved_network.xml --seconds 60 --gui --output runs/watch-gui
     The window runs at real time and closes after the 60 s (p pauses, s steps,
     + and - change the speed); without a screen, prefix xvfb-run -a. -->
<Scenario>
  <World timeStep="0.01" duration="60" seed="1"/>
  <Map width="0.8" length="0.8" floorColor="0.85 0.85 0.85" wallHeight="0.08" wallColor="brown">
    <Box name="island" x="0" y="0.05" sx="0.3" sy="0.2" sz="0.06" color="blue"/>
  </Map>
  <Robot type="epuck" name="r0" x="-0.2" y="-0.36" yaw="0">
    <Sensor type="infrared" name="ir"/>
  </Robot>

  <Plugin name="libann.so"/>

  <Controller name="watcher" type="Plugin:libann.so" class="RobotController" robotToControl="r0">
    <Param name="evolve" value="false"/>
    <Param name="network" value="nets/wall_follower.dot"/>
    <Param name="inputs" value="ir,bias"/>
    <!-- This net was evolved with the latched input timing (docs/plugin.md):
         run it as it was evolved (0.25-0.26 with the immediate default). -->
    <Param name="inputTiming" value="latched"/>
    <Param name="fitness" value="wall-following"/>
    <Param name="ticksPerDriver" value="2000"/>
    <Param name="resetBetweenEvaluations" value="true"/>
  </Controller>
</Scenario>
