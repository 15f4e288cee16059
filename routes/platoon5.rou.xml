<?xml version="1.0" encoding="UTF-8"?>
<!-- A mixed platoon of five controlled cars behind a constant-speed lead (docs/platoons.md section 5.1).
     Every vehicle with <param key="controller"> is controlled (ego first, then front to back by departPos);
     each follower starts at the equilibrium behind the car ahead unless its x0 param says otherwise.
     Run it from Python: sumo_acc.traffic.platoon.sumo_platoon_episode("routes/platoon5.rou.xml")
     The <param> entries are the study's extras; SUMO ignores them (see routes/README.md). -->
<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <vType id="egoCar" carFollowModel="ACC" tau="1.0" minGap="2.5" length="4.5" accel="2.0" decel="3.0"
           emergencyDecel="9.0" maxSpeed="40.0" speedDev="0" color="1,0,0"/>
    <vType id="leadCar" length="5.0" minGap="2.5" accel="4.0" decel="6.0" emergencyDecel="9.0"
           maxSpeed="40.0" sigma="0" speedDev="0" color="0,0,1"/>
    <route id="highway" edges="road"/>
    <vehicle id="ego" type="egoCar" route="highway" depart="0" departLane="0" departPos="200" departSpeed="20" insertionChecks="none">
        <param key="network" value="../networks/highway.net.xml"/>
        <param key="x0" value="5 5 0"/>
        <param key="sensorRange" value="250"/>
        <param key="duration" value="20"/>
        <param key="controller" value="mpc"/>
    </vehicle>
    <!-- followers 27 m apart: d0 2.5 + t_g v 20 + the car ahead's length 4.5 -->
    <vehicle id="car2" type="egoCar" route="highway" depart="0" departLane="0" departPos="173" departSpeed="20" insertionChecks="none">
        <param key="controller" value="drl"/>
    </vehicle>
    <vehicle id="car3" type="egoCar" route="highway" depart="0" departLane="0" departPos="146" departSpeed="20" insertionChecks="none">
        <param key="controller" value="drl"/>
    </vehicle>
    <vehicle id="car4" type="egoCar" route="highway" depart="0" departLane="0" departPos="119" departSpeed="20" insertionChecks="none">
        <param key="controller" value="linear"/>
    </vehicle>
    <vehicle id="car5" type="egoCar" route="highway" depart="0" departLane="0" departPos="92" departSpeed="20" insertionChecks="none">
        <param key="controller" value="sumo-acc"/>
    </vehicle>
    <!-- lead front = ego front 200 + e0 5 + d0 2.5 + t_g v0 20 + lead length 5 -->
    <vehicle id="lead" type="leadCar" route="highway" depart="0" departLane="0" departPos="232.5" departSpeed="25" insertionChecks="none"/>
</routes>
