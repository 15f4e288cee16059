<?xml version="1.0" encoding="UTF-8"?>
<!-- Five controlled cars at equilibrium behind a lead that dips 2 m/s over 6 s and recovers
     (docs/platoons.md section 6.1), every car driven by the batch's controller: each names
     <param key="controller" value=""/> (controlled, no controller of its own: the episode's,
     docs/batch.md "Platoons"). Run by experiments/platoon_sumo.toml. -->
<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <vType id="egoCar" carFollowModel="ACC" tau="1.0" minGap="2.5" length="5.0" accel="2.0" decel="3.0"
           emergencyDecel="9.0" maxSpeed="40.0" speedDev="0" color="1,0,0"/>
    <vType id="leadCar" length="5.0" minGap="2.5" accel="4.0" decel="6.0" emergencyDecel="9.0"
           maxSpeed="40.0" sigma="0" speedDev="0" color="0,0,1"/>
    <route id="highway" edges="road"/>
    <vehicle id="ego" type="egoCar" route="highway" depart="0" departLane="0" departPos="335" departSpeed="20" insertionChecks="none">
        <param key="network" value="../networks/highway.net.xml"/>
        <param key="x0" value="0 0 0"/>
        <param key="sensorRange" value="250"/>
        <param key="duration" value="60"/>
        <param key="controller" value=""/>
    </vehicle>
    <!-- followers 27.5 m apart: d0 2.5 + t_g v 20 + the car ahead's length 5 (x0 = 0 0 0) -->
    <vehicle id="car2" type="egoCar" route="highway" depart="0" departLane="0" departPos="307.5" departSpeed="20" insertionChecks="none">
        <param key="controller" value=""/>
    </vehicle>
    <vehicle id="car3" type="egoCar" route="highway" depart="0" departLane="0" departPos="280" departSpeed="20" insertionChecks="none">
        <param key="controller" value=""/>
    </vehicle>
    <vehicle id="car4" type="egoCar" route="highway" depart="0" departLane="0" departPos="252.5" departSpeed="20" insertionChecks="none">
        <param key="controller" value=""/>
    </vehicle>
    <vehicle id="car5" type="egoCar" route="highway" depart="0" departLane="0" departPos="225" departSpeed="20" insertionChecks="none">
        <param key="controller" value=""/>
    </vehicle>
    <!-- lead front = ego front + d0 2.5 + t_g v0 20 + lead length 5 (x0 = 0) -->
    <vehicle id="lead" type="leadCar" route="highway" depart="0" departLane="0" departPos="362.5" departSpeed="20" insertionChecks="none">
        <param key="disturbance" value="dip depth=2 start=5 length=6"/>
    </vehicle>
</routes>
