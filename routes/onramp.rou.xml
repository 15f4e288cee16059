<?xml version="1.0" encoding="UTF-8"?>
<!-- On-ramp merge (networks/onramp.net.xml): human-driven traffic on the two-lane main road and
     on the ramp; ramp cars merge from the acceleration lane into the main road's right lane by
     SUMO's own lane-change model (LC2013), cutting in between main-road cars, among them the car
     named "ego", which drives the right lane and keeps it. SUMO drives every vehicle here (the
     ego by its ACC vType); the controlled loop runs here in platoon5_onramp.rou.xml
     (networks/README.md). See it with:   sumo-gui -c networks/onramp.sumocfg -->
<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <!-- The ego as in cutin.rou.xml (minGap = d0, tau = t_g, accel/decel = u_max/-u_min); its
         own lane changes for speed, keep-right and cooperation are off: it keeps its lane. -->
    <vType id="egoCar" carFollowModel="ACC" tau="1.0" minGap="2.5" length="4.5" accel="2.0" decel="3.0"
           emergencyDecel="9.0" maxSpeed="25.0" speedDev="0" color="1,0,0"
           laneChangeModel="LC2013" lcSpeedGain="0" lcKeepRight="0" lcCooperative="0"/>
    <!-- Human drivers: Krauss with dawdling, a 10 % spread of desired speeds, LC2013. -->
    <vType id="human" carFollowModel="Krauss" sigma="0.5" tau="1.0" length="5.0" minGap="2.5"
           accel="2.6" decel="4.5" emergencyDecel="9.0" maxSpeed="40.0" speedFactor="1.0" speedDev="0.1"
           laneChangeModel="LC2013" color="1,1,0"/>
    <route id="mainline" edges="main_in merge_zone main_out"/>
    <route id="rampline" edges="ramp merge_zone main_out"/>
    <!-- 2400 veh/h on the main road (1200 per lane), 900 veh/h from the ramp, for 10 minutes. -->
    <flow id="main" type="human" route="mainline" begin="0" end="600" vehsPerHour="2400"
          departLane="random" departSpeed="max"/>
    <flow id="ramp" type="human" route="rampline" begin="0" end="600" vehsPerHour="900"
          departLane="0" departSpeed="max"/>
    <!-- The ego enters once traffic has filled the road, in the right lane. -->
    <vehicle id="ego" type="egoCar" route="mainline" depart="60" departLane="0" departSpeed="max">
        <param key="network" value="../networks/onramp.net.xml"/>
    </vehicle>
</routes>
