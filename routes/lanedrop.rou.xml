<?xml version="1.0" encoding="UTF-8"?>
<!-- Lane drop (networks/lanedrop.net.xml): human-driven traffic on a three-lane road whose right
     lane ends; its cars merge left into the middle lane by SUMO's own lane-change model (LC2013),
     cutting in between the cars there, among them the car named "ego", which keeps the middle
     lane (it continues as the narrow road's right lane). SUMO drives every vehicle here (the ego
     by its ACC vType); the controlled loop runs here in platoon5_lanedrop.rou.xml (networks/README.md).
     See it with:   sumo-gui -c networks/lanedrop.sumocfg -->
<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <vType id="egoCar" carFollowModel="ACC" tau="1.0" minGap="2.5" length="4.5" accel="2.0" decel="3.0"
           emergencyDecel="9.0" maxSpeed="25.0" speedDev="0" color="1,0,0"
           laneChangeModel="LC2013" lcSpeedGain="0" lcKeepRight="0" lcCooperative="0"/>
    <vType id="human" carFollowModel="Krauss" sigma="0.5" tau="1.0" length="5.0" minGap="2.5"
           accel="2.6" decel="4.5" emergencyDecel="9.0" maxSpeed="40.0" speedFactor="1.0" speedDev="0.1"
           laneChangeModel="LC2013" color="1,1,0"/>
    <route id="through" edges="wide narrow"/>
    <!-- 2400 veh/h over the three lanes (800 per lane) for 10 minutes: the two remaining lanes
         carry 1200 veh/h each after the drop. -->
    <flow id="bg" type="human" route="through" begin="0" end="600" vehsPerHour="2400"
          departLane="random" departSpeed="max"/>
    <vehicle id="ego" type="egoCar" route="through" depart="60" departLane="1" departSpeed="max">
        <param key="network" value="../networks/lanedrop.net.xml"/>
    </vehicle>
</routes>
