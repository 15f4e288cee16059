<?xml version="1.0" encoding="UTF-8"?>
<!-- Five controlled cars through the lane drop (networks/lanedrop.net.xml, docs/traffic.md "Networks"):
     the platoon drives the middle lane over two edges (wide lane 1, narrow lane 0) behind a lead at
     25 m/s; traffic in the right lane (wide lane 0, which ends at 1.5 km) must merge left into the
     platoon's lane by SUMO's own lane-change model (LC2013); the platoon passes the drop from t = 28 s
     (ego) to about 45 s (tail). Traffic in the left lane as well. The lead yields (brakes for a car
     merging in front of it instead of driving through it).
     Run it: sumo_acc.traffic.platoon.sumo_platoon_episode("routes/platoon5_lanedrop.rou.xml") -->
<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <vType id="egoCar" carFollowModel="ACC" tau="1.0" minGap="2.5" length="4.5" accel="2.0" decel="3.0"
           emergencyDecel="9.0" maxSpeed="33.0" speedDev="0" color="1,0,0"/>
    <vType id="leadCar" length="5.0" minGap="2.5" accel="4.0" decel="6.0" emergencyDecel="9.0"
           maxSpeed="33.0" sigma="0" speedDev="0" color="0,0,1"/>
    <!-- Human drivers: Krauss with dawdling, a 10 % spread of desired speeds, LC2013. -->
    <vType id="human" carFollowModel="Krauss" sigma="0.2" tau="1.0" length="5.0" minGap="2.5"
           accel="2.6" decel="4.5" emergencyDecel="9.0" maxSpeed="40.0" speedFactor="0.8" speedDev="0.1"
           laneChangeModel="LC2013" lcAssertive="2" color="1,1,0"/>
    <vType id="slow" carFollowModel="Krauss" sigma="0.2" tau="1.0" length="5.0" minGap="2.5"
           accel="2.6" decel="4.5" emergencyDecel="9.0" maxSpeed="40.0" speedFactor="0.625" speedDev="0.02"
           laneChangeModel="LC2013" lcAssertive="3" color="1,0.6,0"/>
    <route id="through" edges="wide narrow"/>
    <vehicle id="ego" type="egoCar" route="through" depart="0" departLane="1" departPos="800" departSpeed="25" insertionChecks="none">
        <param key="network" value="../networks/lanedrop.net.xml"/>
        <param key="x0" value="0 0 0"/>
        <param key="duration" value="100"/>
        <param key="controller" value="mpc"/>
    </vehicle>
    <!-- followers 32 m apart at equilibrium: d0 2.5 + t_g v 25 + the car ahead's length 4.5 -->
    <vehicle id="car2" type="egoCar" route="through" depart="0" departLane="1" departPos="768" departSpeed="25" insertionChecks="none">
        <param key="controller" value="mpc"/>
    </vehicle>
    <vehicle id="car3" type="egoCar" route="through" depart="0" departLane="1" departPos="736" departSpeed="25" insertionChecks="none">
        <param key="controller" value="linear"/>
    </vehicle>
    <vehicle id="car4" type="egoCar" route="through" depart="0" departLane="1" departPos="704" departSpeed="25" insertionChecks="none">
        <param key="controller" value="linear"/>
    </vehicle>
    <vehicle id="car5" type="egoCar" route="through" depart="0" departLane="1" departPos="672" departSpeed="25" insertionChecks="none">
        <param key="controller" value="drl"/>
    </vehicle>
    <!-- lead front = ego front 800 + d0 2.5 + t_g v0 25 + lead length 5 -->
    <vehicle id="lead" type="leadCar" route="through" depart="0" departLane="1" departPos="832.5" departSpeed="25" insertionChecks="none">
        <param key="yield" value="true"/>
    </vehicle>
    <!-- At t = 0 six cars beside the platoon in the ending lane, 40 m apart, at the platoon's speed:
         they reach the drop with it and must merge into its gaps (accepting a third of the safe gap). -->
    <vehicle id="r0" type="slow" route="through" depart="0" departLane="0" departPos="860" departSpeed="25"/>
    <vehicle id="r1" type="slow" route="through" depart="0" departLane="0" departPos="820" departSpeed="25"/>
    <vehicle id="r2" type="slow" route="through" depart="0" departLane="0" departPos="780" departSpeed="25"/>
    <vehicle id="r3" type="slow" route="through" depart="0" departLane="0" departPos="740" departSpeed="25"/>
    <vehicle id="r4" type="slow" route="through" depart="0" departLane="0" departPos="700" departSpeed="25"/>
    <vehicle id="r5" type="slow" route="through" depart="0" departLane="0" departPos="660" departSpeed="25"/>
    <!-- 1500 veh/h in the ending right lane (one every 2.4 s), 1200 veh/h in the left lane. -->
    <flow id="right" type="human" route="through" begin="0" end="100" vehsPerHour="1500"
          departLane="0" departSpeed="max"/>
    <flow id="left" type="human" route="through" begin="0" end="100" vehsPerHour="1200"
          departLane="2" departSpeed="max"/>
</routes>
