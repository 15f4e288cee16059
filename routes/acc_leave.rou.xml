<?xml version="1.0" encoding="UTF-8"?>
<!-- ACC modes, the leader leaves the lane (docs/observation.md section 4): steady following at 20 m/s below the set speed 30 m/s, x0 = [0, 0, 0]; at t = 10 s the lead changes to the left lane, the gap jumps to a car about 120 m ahead of the lead driving at 25 m/s, which the ACC approaches from cruise.
     Run it the way the study does:   sumo-acc sumo, with this file (routes/acc_leave.rou.xml) as its route
     The <param> entries are the study's extras; SUMO ignores them (see sumo_acc/traffic/scenario.py). -->
<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <vType id="egoCar" carFollowModel="ACC" tau="1.0" minGap="2.5" length="4.5" accel="2.0" decel="3.0"
           emergencyDecel="9.0" maxSpeed="40.0" speedDev="0" color="1,0,0"/>
    <vType id="leadCar" length="5.0" minGap="2.5" accel="4.0" decel="6.0" emergencyDecel="9.0"
           maxSpeed="40.0" sigma="0" speedDev="0" color="0,0,1"/>
    <!-- the car ahead: SUMO drives it at its maximum speed 25 m/s, it keeps its lane -->
    <vType id="farCar" length="5.0" minGap="2.5" accel="2.6" decel="4.5" maxSpeed="25.0" sigma="0"
           speedDev="0" lcStrategic="-1" lcSpeedGain="0" lcKeepRight="0" color="0,1,0"/>
    <route id="highway" edges="road"/>
    <vehicle id="ego" type="egoCar" route="highway" depart="0" departLane="0" departPos="50" departSpeed="20" insertionChecks="none">
        <param key="network" value="../networks/highway.net.xml"/>
        <param key="x0" value="0 0 0"/>
        <param key="sensorRange" value="150"/>
        <param key="setSpeed" value="30"/>
        <param key="duration" value="40"/>
    </vehicle>
    <!-- lead front = ego front 50 + e0 0 + d0 2.5 + t_g v0 20 + lead length 5 -->
    <vehicle id="lead" type="leadCar" route="highway" depart="0" departLane="0" departPos="77.5" departSpeed="20" insertionChecks="none">
        <param key="leaveAt" value="10"/>
    </vehicle>
    <vehicle id="far" type="farCar" route="highway" depart="0" departLane="0" departPos="150" departSpeed="25" insertionChecks="none"/>
</routes>
