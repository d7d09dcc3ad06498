<?xml version="1.0"?>
<!-- Ten e-pucks gathering food in one arena, each evolving its own controller
     online with GNARL island (population 10, 10 s evaluations, no resets), and
     exchanging networks (docs/swarm-evolution.md): every 30 s each robot
     broadcasts its best network so far over its range-and-bearing device
     (32 bytes a tick, 0.5 m, 5 % packet loss, so a network takes about 10-20
     ticks), and a robot that hears one completely, from a sender whose
     fitness is above its own best so far (exchangeAccept=best), takes it as
     a migrant. 7,200 simulated s: long enough for the isolated robots to
     level off (docs/results/swarm.md, "Run length"). Every
     network heard is a row of OUTPUT/migrations.csv. The same scenario
     without exchange differs only in the `exchange` parameter of the ten
     controllers:
       scripts/swarm_exchange_variant.sh off > /tmp/swarm_isolated.xml
     Runs as shipped:
       swarmsim scenarios/swarm_exchange.xml --output runs/exchange
       swarmsim scenarios/swarm_exchange.xml --seeds 1-30 --workers 2 --output runs/exchange30
     The measured comparison: docs/results/swarm.md. -->
<Scenario>
  <World timeStep="0.01" duration="7200" seed="1"/>
  <Map width="1.4" length="1.4" floorColor="0.85 0.85 0.85" wallHeight="0.08" wallColor="brown">
    <Cylinder name="pillar" x="0" y="0" radius="0.08" height="0.08" color="red"/>
  </Map>
  <Robot type="epuck" name="r0" x="0.450" y="0.000" yaw="90">
    <Sensor type="infrared" name="ir"/>
    <Sensor type="camera" name="camera" pixels="24" fov="60"/>
    <Sensor type="range-and-bearing" name="rab" range="0.5" bytes="32" loss="0.05"/>
  </Robot>
  <Robot type="epuck" name="r1" x="0.364" y="0.265" yaw="179">
    <Sensor type="infrared" name="ir"/>
    <Sensor type="camera" name="camera" pixels="24" fov="60"/>
    <Sensor type="range-and-bearing" name="rab" range="0.5" bytes="32" loss="0.05"/>
  </Robot>
  <Robot type="epuck" name="r2" x="0.139" y="0.428" yaw="178">
    <Sensor type="infrared" name="ir"/>
    <Sensor type="camera" name="camera" pixels="24" fov="60"/>
    <Sensor type="range-and-bearing" name="rab" range="0.5" bytes="32" loss="0.05"/>
  </Robot>
  <Robot type="epuck" name="r3" x="-0.139" y="0.428" yaw="-93">
    <Sensor type="infrared" name="ir"/>
    <Sensor type="camera" name="camera" pixels="24" fov="60"/>
    <Sensor type="range-and-bearing" name="rab" range="0.5" bytes="32" loss="0.05"/>
  </Robot>
  <Robot type="epuck" name="r4" x="-0.364" y="0.265" yaw="-94">
    <Sensor type="infrared" name="ir"/>
    <Sensor type="camera" name="camera" pixels="24" fov="60"/>
    <Sensor type="range-and-bearing" name="rab" range="0.5" bytes="32" loss="0.05"/>
  </Robot>
  <Robot type="epuck" name="r5" x="-0.450" y="0.000" yaw="-5">
    <Sensor type="infrared" name="ir"/>
    <Sensor type="camera" name="camera" pixels="24" fov="60"/>
    <Sensor type="range-and-bearing" name="rab" range="0.5" bytes="32" loss="0.05"/>
  </Robot>
  <Robot type="epuck" name="r6" x="-0.364" y="-0.265" yaw="-6">
    <Sensor type="infrared" name="ir"/>
    <Sensor type="camera" name="camera" pixels="24" fov="60"/>
    <Sensor type="range-and-bearing" name="rab" range="0.5" bytes="32" loss="0.05"/>
  </Robot>
  <Robot type="epuck" name="r7" x="-0.139" y="-0.428" yaw="-7">
    <Sensor type="infrared" name="ir"/>
    <Sensor type="camera" name="camera" pixels="24" fov="60"/>
    <Sensor type="range-and-bearing" name="rab" range="0.5" bytes="32" loss="0.05"/>
  </Robot>
  <Robot type="epuck" name="r8" x="0.139" y="-0.428" yaw="82">
    <Sensor type="infrared" name="ir"/>
    <Sensor type="camera" name="camera" pixels="24" fov="60"/>
    <Sensor type="range-and-bearing" name="rab" range="0.5" bytes="32" loss="0.05"/>
  </Robot>
  <Robot type="epuck" name="r9" x="0.364" y="-0.265" yaw="81">
    <Sensor type="infrared" name="ir"/>
    <Sensor type="camera" name="camera" pixels="24" fov="60"/>
    <Sensor type="range-and-bearing" name="rab" range="0.5" bytes="32" loss="0.05"/>
  </Robot>

  <Plugin name="libann.so">
    <Param name="food" value="12"/>
    <Param name="foodColor" value="0.5 0 0.5"/>
    <Param name="eatDistance" value="0.06"/>
  </Plugin>

  <Controller name="forager0" type="Plugin:libann.so" class="RobotController" robotToControl="r0">
    <Param name="algorithm" value="gnarl-island"/>
    <Param name="PopulationSize" value="10"/>
    <Param name="fitness" value="food-gathering"/>
    <Param name="fitness.motionWeight" value="0.5"/>
    <Param name="ticksPerDriver" value="1000"/>
    <Param name="resetBetweenEvaluations" value="false"/>
    <Param name="inputs" value="ir,food,bias"/>
    <Param name="food.sectors" value="3"/>
    <Param name="savePng" value="false"/>
    <Param name="exchange" value="true"/>
    <Param name="exchangeSend" value="best"/>
    <Param name="exchangeInterval" value="3000"/>
    <Param name="exchangeAccept" value="best"/>
  </Controller>
  <Controller name="forager1" type="Plugin:libann.so" class="RobotController" robotToControl="r1">
    <Param name="algorithm" value="gnarl-island"/>
    <Param name="PopulationSize" value="10"/>
    <Param name="fitness" value="food-gathering"/>
    <Param name="fitness.motionWeight" value="0.5"/>
    <Param name="ticksPerDriver" value="1000"/>
    <Param name="resetBetweenEvaluations" value="false"/>
    <Param name="inputs" value="ir,food,bias"/>
    <Param name="food.sectors" value="3"/>
    <Param name="savePng" value="false"/>
    <Param name="exchange" value="true"/>
    <Param name="exchangeSend" value="best"/>
    <Param name="exchangeInterval" value="3000"/>
    <Param name="exchangeAccept" value="best"/>
  </Controller>
  <Controller name="forager2" type="Plugin:libann.so" class="RobotController" robotToControl="r2">
    <Param name="algorithm" value="gnarl-island"/>
    <Param name="PopulationSize" value="10"/>
    <Param name="fitness" value="food-gathering"/>
    <Param name="fitness.motionWeight" value="0.5"/>
    <Param name="ticksPerDriver" value="1000"/>
    <Param name="resetBetweenEvaluations" value="false"/>
    <Param name="inputs" value="ir,food,bias"/>
    <Param name="food.sectors" value="3"/>
    <Param name="savePng" value="false"/>
    <Param name="exchange" value="true"/>
    <Param name="exchangeSend" value="best"/>
    <Param name="exchangeInterval" value="3000"/>
    <Param name="exchangeAccept" value="best"/>
  </Controller>
  <Controller name="forager3" type="Plugin:libann.so" class="RobotController" robotToControl="r3">
    <Param name="algorithm" value="gnarl-island"/>
    <Param name="PopulationSize" value="10"/>
    <Param name="fitness" value="food-gathering"/>
    <Param name="fitness.motionWeight" value="0.5"/>
    <Param name="ticksPerDriver" value="1000"/>
    <Param name="resetBetweenEvaluations" value="false"/>
    <Param name="inputs" value="ir,food,bias"/>
    <Param name="food.sectors" value="3"/>
    <Param name="savePng" value="false"/>
    <Param name="exchange" value="true"/>
    <Param name="exchangeSend" value="best"/>
    <Param name="exchangeInterval" value="3000"/>
    <Param name="exchangeAccept" value="best"/>
  </Controller>
  <Controller name="forager4" type="Plugin:libann.so" class="RobotController" robotToControl="r4">
    <Param name="algorithm" value="gnarl-island"/>
    <Param name="PopulationSize" value="10"/>
    <Param name="fitness" value="food-gathering"/>
    <Param name="fitness.motionWeight" value="0.5"/>
    <Param name="ticksPerDriver" value="1000"/>
    <Param name="resetBetweenEvaluations" value="false"/>
    <Param name="inputs" value="ir,food,bias"/>
    <Param name="food.sectors" value="3"/>
    <Param name="savePng" value="false"/>
    <Param name="exchange" value="true"/>
    <Param name="exchangeSend" value="best"/>
    <Param name="exchangeInterval" value="3000"/>
    <Param name="exchangeAccept" value="best"/>
  </Controller>
  <Controller name="forager5" type="Plugin:libann.so" class="RobotController" robotToControl="r5">
    <Param name="algorithm" value="gnarl-island"/>
    <Param name="PopulationSize" value="10"/>
    <Param name="fitness" value="food-gathering"/>
    <Param name="fitness.motionWeight" value="0.5"/>
    <Param name="ticksPerDriver" value="1000"/>
    <Param name="resetBetweenEvaluations" value="false"/>
    <Param name="inputs" value="ir,food,bias"/>
    <Param name="food.sectors" value="3"/>
    <Param name="savePng" value="false"/>
    <Param name="exchange" value="true"/>
    <Param name="exchangeSend" value="best"/>
    <Param name="exchangeInterval" value="3000"/>
    <Param name="exchangeAccept" value="best"/>
  </Controller>
  <Controller name="forager6" type="Plugin:libann.so" class="RobotController" robotToControl="r6">
    <Param name="algorithm" value="gnarl-island"/>
    <Param name="PopulationSize" value="10"/>
    <Param name="fitness" value="food-gathering"/>
    <Param name="fitness.motionWeight" value="0.5"/>
    <Param name="ticksPerDriver" value="1000"/>
    <Param name="resetBetweenEvaluations" value="false"/>
    <Param name="inputs" value="ir,food,bias"/>
    <Param name="food.sectors" value="3"/>
    <Param name="savePng" value="false"/>
    <Param name="exchange" value="true"/>
    <Param name="exchangeSend" value="best"/>
    <Param name="exchangeInterval" value="3000"/>
    <Param name="exchangeAccept" value="best"/>
  </Controller>
  <Controller name="forager7" type="Plugin:libann.so" class="RobotController" robotToControl="r7">
    <Param name="algorithm" value="gnarl-island"/>
    <Param name="PopulationSize" value="10"/>
    <Param name="fitness" value="food-gathering"/>
    <Param name="fitness.motionWeight" value="0.5"/>
    <Param name="ticksPerDriver" value="1000"/>
    <Param name="resetBetweenEvaluations" value="false"/>
    <Param name="inputs" value="ir,food,bias"/>
    <Param name="food.sectors" value="3"/>
    <Param name="savePng" value="false"/>
    <Param name="exchange" value="true"/>
    <Param name="exchangeSend" value="best"/>
    <Param name="exchangeInterval" value="3000"/>
    <Param name="exchangeAccept" value="best"/>
  </Controller>
  <Controller name="forager8" type="Plugin:libann.so" class="RobotController" robotToControl="r8">
    <Param name="algorithm" value="gnarl-island"/>
    <Param name="PopulationSize" value="10"/>
    <Param name="fitness" value="food-gathering"/>
    <Param name="fitness.motionWeight" value="0.5"/>
    <Param name="ticksPerDriver" value="1000"/>
    <Param name="resetBetweenEvaluations" value="false"/>
    <Param name="inputs" value="ir,food,bias"/>
    <Param name="food.sectors" value="3"/>
    <Param name="savePng" value="false"/>
    <Param name="exchange" value="true"/>
    <Param name="exchangeSend" value="best"/>
    <Param name="exchangeInterval" value="3000"/>
    <Param name="exchangeAccept" value="best"/>
  </Controller>
  <Controller name="forager9" type="Plugin:libann.so" class="RobotController" robotToControl="r9">
    <Param name="algorithm" value="gnarl-island"/>
    <Param name="PopulationSize" value="10"/>
    <Param name="fitness" value="food-gathering"/>
    <Param name="fitness.motionWeight" value="0.5"/>
    <Param name="ticksPerDriver" value="1000"/>
    <Param name="resetBetweenEvaluations" value="false"/>
    <Param name="inputs" value="ir,food,bias"/>
    <Param name="food.sectors" value="3"/>
    <Param name="savePng" value="false"/>
    <Param name="exchange" value="true"/>
    <Param name="exchangeSend" value="best"/>
    <Param name="exchangeInterval" value="3000"/>
    <Param name="exchangeAccept" value="best"/>
  </Controller>
</Scenario>
