<?xml version="1.0"?>
<!-- A swarm of four e-pucks gathering food, each evolving its own controller
     online with its own ONE-NEAT population of 10 (thesis 5.3.2, 5.3.4; with
     gnarl-island instead the robots find much less food in the same time,
     docs/results/simulation.md): no robot waits for another, and none is
     teleported — after each 20 s
     evaluation the next network takes over where the robot stands. Ten food
     balls; a robot eats one by driving within 6 cm of it, and a new one
     appears at a random free place. Runs as shipped (one log folder per
     robot in runs/swarm):
       swarmsim scenarios/swarm_food_gathering.xml --output runs/swarm
       xvfb-run -a swarmsim scenarios/swarm_food_gathering.xml --screenshot swarm.png -->
<Scenario>
  <World timeStep="0.01" duration="3600" seed="3"/>
  <!-- A pillar in the centre: food is never placed inside it
       (GameManager::floorIsFree, docs/plugin.md). -->
  <Map width="1.2" length="1.2" floorColor="0.85 0.85 0.85" wallHeight="0.08" wallColor="brown">
    <Cylinder name="pillar" x="0" y="0" radius="0.08" height="0.08" color="red"/>
  </Map>
  <Robot type="epuck" name="r0" x="-0.3" y="-0.3" yaw="45">
    <Sensor type="infrared" name="ir"/>
    <Sensor type="camera" name="camera" pixels="24" fov="60"/>
  </Robot>
  <Robot type="epuck" name="r1" x="0.3" y="-0.3" yaw="135" color="orange">
    <Sensor type="infrared" name="ir"/>
    <Sensor type="camera" name="camera" pixels="24" fov="60"/>
  </Robot>
  <Robot type="epuck" name="r2" x="0.3" y="0.3" yaw="-135" color="cyan">
    <Sensor type="infrared" name="ir"/>
    <Sensor type="camera" name="camera" pixels="24" fov="60"/>
  </Robot>
  <Robot type="epuck" name="r3" x="-0.3" y="0.3" yaw="-45" color="yellow">
    <Sensor type="infrared" name="ir"/>
    <Sensor type="camera" name="camera" pixels="24" fov="60"/>
  </Robot>

  <Plugin name="libann.so">
    <Param name="food" value="10"/>
    <Param name="foodColor" value="0.5 0 0.5"/>
    <Param name="eatDistance" value="0.06"/>
  </Plugin>

  <Controller name="forager0" type="Plugin:libann.so" class="RobotController" robotToControl="r0">
    <Param name="algorithm" value="one-neat"/>
    <Param name="PopulationSize" value="10"/>
    <Param name="fitness" value="food-gathering"/>
    <Param name="fitness.motionWeight" value="0.5"/>
    <Param name="ticksPerDriver" value="2000"/>
    <Param name="resetBetweenEvaluations" value="false"/>
    <Param name="inputs" value="ir,food,bias"/>
    <Param name="food.sectors" value="3"/>
  </Controller>
  <Controller name="forager1" type="Plugin:libann.so" class="RobotController" robotToControl="r1">
    <Param name="algorithm" value="one-neat"/>
    <Param name="PopulationSize" value="10"/>
    <Param name="fitness" value="food-gathering"/>
    <Param name="fitness.motionWeight" value="0.5"/>
    <Param name="ticksPerDriver" value="2000"/>
    <Param name="resetBetweenEvaluations" value="false"/>
    <Param name="inputs" value="ir,food,bias"/>
    <Param name="food.sectors" value="3"/>
  </Controller>
  <Controller name="forager2" type="Plugin:libann.so" class="RobotController" robotToControl="r2">
    <Param name="algorithm" value="one-neat"/>
    <Param name="PopulationSize" value="10"/>
    <Param name="fitness" value="food-gathering"/>
    <Param name="fitness.motionWeight" value="0.5"/>
    <Param name="ticksPerDriver" value="2000"/>
    <Param name="resetBetweenEvaluations" value="false"/>
    <Param name="inputs" value="ir,food,bias"/>
    <Param name="food.sectors" value="3"/>
  </Controller>
  <Controller name="forager3" type="Plugin:libann.so" class="RobotController" robotToControl="r3">
    <Param name="algorithm" value="one-neat"/>
    <Param name="PopulationSize" value="10"/>
    <Param name="fitness" value="food-gathering"/>
    <Param name="fitness.motionWeight" value="0.5"/>
    <Param name="ticksPerDriver" value="2000"/>
    <Param name="resetBetweenEvaluations" value="false"/>
    <Param name="inputs" value="ir,food,bias"/>
    <Param name="food.sectors" value="3"/>
  </Controller>
</Scenario>
