<?xml version="1.0"?>
<!-- Wall following, one e-puck evolving its controller online. The fitness
     (docs/fitness-functions.md) rewards driving forward while the right-hand
     infrared sensor (ps2) reads 0.1 of its maximum (about 1.7 cm from the
     wall) and nothing is straight ahead. Inputs: 8 IR sensors in [0, 1] and a
     bias; outputs: the two wheels. The robot starts beside the south wall,
     facing east, and returns there after every 20 s evaluation. Runs as
     shipped (headless, logs and best networks in runs/wall):
       swarmsim scenarios/wall_following.xml --output runs/wall
       xvfb-run -a swarmsim scenarios/wall_following.xml --screenshot wall.png -->
<Scenario>
  <World timeStep="0.01" duration="3600" seed="1"/>
  <Map width="0.8" length="0.8" floorColor="0.85 0.85 0.85" wallHeight="0.08" wallColor="brown">
    <Box name="island" x="0" y="0.05" sx="0.3" sy="0.2" sz="0.06" color="blue"/>
  </Map>
  <Robot type="epuck" name="r0" x="-0.2" y="-0.36" yaw="0">
    <Sensor type="infrared" name="ir"/>
  </Robot>

  <Plugin name="libann.so"/>

  <Controller name="follower" type="Plugin:libann.so" class="RobotController" robotToControl="r0">
    <!-- ONE-NEAT evolved the best wall followers in docs/results/simulation.md;
         gnarl-classic, gnarl-island, eant (with mu, lambda), neat also run. -->
    <Param name="algorithm" value="one-neat"/>
    <Param name="PopulationSize" value="10"/>
    <Param name="fitness" value="wall-following"/>
    <Param name="fitness.side" value="right"/>
    <Param name="fitness.target" value="0.1"/>
    <Param name="ticksPerDriver" value="2000"/>
    <Param name="resetBetweenEvaluations" value="true"/>
    <Param name="inputs" value="ir,bias"/>
    <Param name="stopEvolutionFitness" value="0.8"/>
    <Param name="reevaluate" value="3"/>
  </Controller>
</Scenario>
