<?xml version="1.0"?>
<!-- Obstacle avoidance (Floreano & Mondada 1994), one e-puck evolving its
     controller online: fitness = mean over the evaluation of
     V (1 - sqrt(dv)) (1 - i) — fast, straight, away from obstacles. Inputs:
     8 IR sensors in [0, 1] and a bias; outputs: the two wheels. A walled
     arena with four obstacles; the robot returns to its start pose after
     every 15 s evaluation. Runs as shipped (headless, logs in runs/avoid):
       swarmsim scenarios/obstacle_avoidance.xml --output runs/avoid
       xvfb-run -a swarmsim scenarios/obstacle_avoidance.xml --screenshot avoid.png -->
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
    <!-- NEAT and EANT did best in docs/results/simulation.md (random search
         too, with this small network); any registered algorithm runs. -->
    <Param name="algorithm" value="neat"/>
    <!-- The units of the runs in docs/results/simulation.md (NEAT's defaults
         until 2026-12-15; now the NEAT paper's sigmoid, WeightScale 4.9).
         WeightScale is NEAT's: drop it with another algorithm. -->
    <Param name="HiddenActivation" value="linear"/>
    <Param name="OutputActivation" value="linear"/>
    <Param name="WeightScale" value="1"/>
    <Param name="PopulationSize" value="10"/>
    <Param name="fitness" value="obstacle-avoidance"/>
    <Param name="ticksPerDriver" value="1500"/>
    <Param name="resetBetweenEvaluations" value="true"/>
    <Param name="inputs" value="ir,bias"/>
    <Param name="stopEvolutionFitness" value="0.9"/>
    <Param name="reevaluate" value="3"/>
  </Controller>
</Scenario>
