<?xml version="1.0"?>
<!-- Watch a saved food gatherer: evolution off. The e-puck and the 6 food
     balls of food_gathering.xml; the robot drives with the network saved in
     nets/food_gatherer.dot: the best network of the NEAT food run of seed 5
     in docs/results/simulation.md (7200 s; docs/results/simulation_runs.sh,
     its food_gathering/neat/5/forager/best.dot), the one of the five NEAT
     runs whose best network re-evaluated best. Every 20 s evaluation starts
     from the start pose (reset); the food lies where the run's seed puts it.
     It drives straight across the arena and turns at each wall, eating the
     balls on its way: 4-5 balls in most evaluations.
     Its evaluations are scored and logged (phase "watch"). Runs as shipped:
       swarmsim scenarios/watch_food_gatherer.xml --output runs/watch-food
       swarmsim scenarios/watch_food_gatherer.xml --gui --output runs/watch-food-gui
     The window runs at real time and closes after the 60 s (p pauses, s steps,
     + and - change the speed); without a screen, prefix xvfb-run -a. -->
<Scenario>
  <World timeStep="0.01" duration="60" seed="1"/>
  <Map width="0.8" length="0.8" floorColor="0.85 0.85 0.85" wallHeight="0.08" wallColor="brown"/>
  <Robot type="epuck" name="r0" x="0" y="0" yaw="0">
    <Sensor type="infrared" name="ir"/>
    <Sensor type="camera" name="camera" pixels="24" fov="60"/>
  </Robot>

  <Plugin name="libann.so">
    <Param name="food" value="6"/>
    <Param name="foodRadius" value="0.015"/>
    <Param name="foodColor" value="0.5 0 0.5"/>
    <Param name="eatDistance" value="0.06"/>
  </Plugin>

  <Controller name="gatherer" type="Plugin:libann.so" class="RobotController" robotToControl="r0">
    <Param name="evolve" value="false"/>
    <!-- The network file gives its own units (NEAT's linear neurons). -->
    <Param name="network" value="nets/food_gatherer.dot"/>
    <Param name="fitness" value="food-gathering"/>
    <Param name="fitness.motionWeight" value="0.5"/>
    <Param name="ticksPerDriver" value="2000"/>
    <Param name="resetBetweenEvaluations" value="true"/>
    <Param name="inputs" value="ir,food,bias"/>
    <Param name="food.camera" value="camera"/>
    <Param name="food.color" value="0.5 0 0.5"/>
    <Param name="food.sectors" value="3"/>
  </Controller>
</Scenario>
