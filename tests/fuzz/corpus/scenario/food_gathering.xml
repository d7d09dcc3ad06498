<?xml version="1.0"?>
<!-- Food gathering, one e-puck evolving its controller online (thesis 5.3.4).
     libann.so's GlobalFoodController keeps 6 purple food balls in the arena;
     the robot eats one by driving within 6 cm of it. The network sees the 8
     infrared sensors ([0, 1]) and the food virtual sensor over 3 sectors of the
     camera (left, centre, right) and a bias; its 2 outputs drive the wheels.
     Every 20 s simulated (2000 ticks) the number of food items found (plus
     0.5 x the obstacle-avoidance score) goes to NEAT, which hands out the next
     network; the robot carries on from where it stands. Runs as shipped (headless, logs in runs/food):
       swarmsim scenarios/food_gathering.xml --output runs/food
       xvfb-run -a swarmsim scenarios/food_gathering.xml --screenshot food.png -->
<Scenario>
  <World timeStep="0.01" duration="3600" seed="1"/>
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

  <Controller name="forager" type="Plugin:libann.so" class="RobotController" robotToControl="r0">
    <!-- NEAT found the most food in docs/results/simulation.md. With GNARL
         (gnarl-classic) also give its fmax (eq. 4.2), since food is unbounded:
         <Param name="MaxFitness" value="10"/> -->
    <Param name="algorithm" value="neat"/>
    <!-- The units of the runs in docs/results/simulation.md (NEAT's defaults
         until 2026-12-15; now the NEAT paper's sigmoid, WeightScale 4.9).
         WeightScale is NEAT's: drop it with another algorithm. -->
    <Param name="HiddenActivation" value="linear"/>
    <Param name="OutputActivation" value="linear"/>
    <Param name="WeightScale" value="1"/>
    <Param name="PopulationSize" value="10"/>
    <Param name="fitness" value="food-gathering"/>
    <Param name="fitness.motionWeight" value="0.5"/>
    <Param name="ticksPerDriver" value="2000"/>
    <Param name="resetBetweenEvaluations" value="false"/>
    <Param name="inputs" value="ir,food,bias"/>
    <Param name="food.camera" value="camera"/>
    <Param name="food.color" value="0.5 0 0.5"/>
    <Param name="food.sectors" value="3"/>
    <Param name="stopEvolutionFitness" value="25"/>
    <Param name="reevaluate" value="3"/>
  </Controller>
</Scenario>
