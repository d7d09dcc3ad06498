<?xml version="1.0"?>
<!-- Obstacle avoidance (Floreano & Mondada 1994) evolved offline: every
     network of a generation is evaluated in fresh copies of this world from
     its start, 2 worlds of 5 s each with their own seeds, the score being the
     mean; fitness = mean over an evaluation of V (1 - sqrt(dv)) (1 - i) —
     fast, straight, away from obstacles. Inputs: 8 IR sensors in [0, 1] and
     a bias; outputs: the two wheels. The same arena as obstacle_avoidance.xml.
     10 generations of 10 networks, then the best re-evaluated 3 times; a few
     seconds on one core, logs in runs/offline:
       swarmsim scenarios/offline_obstacle_avoidance.xml --output runs/offline --workers 2
       mpirun -np 4 swarmsim scenarios/offline_obstacle_avoidance.xml --output runs/offline
     Watch the best network: runs/offline/avoider/best.dot with evolve=false
     (scenarios/watch_saved_network.xml). -->
<Scenario>
  <World timeStep="0.01" duration="3600" seed="1"/>
  <Map width="0.8" length="0.8" floorColor="0.85 0.85 0.85" wallHeight="0.08" wallColor="brown">
    <Box name="b1" x="0.2" y="0.2" sx="0.1" sy="0.1" sz="0.06" yaw="20" color="blue"/>
    <Box name="b2" x="-0.2" y="-0.18" sx="0.16" sy="0.05" sz="0.06" yaw="-30" color="blue"/>
    <Cylinder name="c1" x="-0.18" y="0.2" radius="0.04" height="0.08" color="red"/>
    <Cylinder name="c2" x="0.2" y="-0.2" radius="0.03" height="0.08" color="red"/>
  </Map>
  <Robot type="epuck" name="r0" x="0" y="0" yaw="30">
    <Sensor type="infrared" name="ir"/>
  </Robot>

  <Plugin name="libann.so"/>

  <Controller name="avoider" type="Plugin:libann.so" class="RobotController" robotToControl="r0">
    <Param name="mode" value="offline"/>
    <Param name="evaluations" value="2"/>
    <Param name="evaluationTime" value="5"/>
    <Param name="stopEvolutionGeneration" value="10"/>
    <Param name="reevaluate" value="3"/>
    <Param name="algorithm" value="neat"/>
    <Param name="HiddenActivation" value="linear"/>
    <Param name="OutputActivation" value="linear"/>
    <Param name="WeightScale" value="1"/>
    <Param name="PopulationSize" value="10"/>
    <Param name="fitness" value="obstacle-avoidance"/>
    <Param name="inputs" value="ir,bias"/>
  </Controller>
</Scenario>
