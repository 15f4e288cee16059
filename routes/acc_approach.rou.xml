<?xml version="1.0" encoding="UTF-8"?>
<!-- ACC modes, approach from cruise (docs/observation.md section 4): the ego cruises at its set speed 30 m/s with no leader in its 150 m sensor range; a lead at 20 m/s starts 200 m ahead and comes into range after 5 s; the ACC must switch from cruise to follow without a jerk spike.
     Run it the way the study does:   sumo-acc sumo, with this file (routes/acc_approach.rou.xml) as its route
     The <param> entries are the study's extras; SUMO ignores them (see sumo_acc/traffic/scenario.py). -->
<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <vType id="egoCar" carFollowModel="ACC" tau="1.0" minGap="2.5" length="4.5" accel="2.0" decel="3.0"
           emergencyDecel="9.0" maxSpeed="40.0" speedDev="0" color="1,0,0"/>
    <vType id="leadCar" length="5.0" minGap="2.5" accel="4.0" decel="6.0" emergencyDecel="9.0"
           maxSpeed="40.0" sigma="0" speedDev="0" color="0,0,1"/>
    <route id="highway" edges="road"/>
    <vehicle id="ego" type="egoCar" route="highway" depart="0" departLane="0" departPos="50" departSpeed="30" insertionChecks="none">
        <param key="network" value="../networks/highway.net.xml"/>
        <param key="x0" value="167.5 -10 0"/>
        <param key="sensorRange" value="150"/>
        <param key="setSpeed" value="30"/>
        <param key="duration" value="40"/>
    </vehicle>
    <!-- lead front = ego front 50 + gap 200 (e0 167.5 + d0 2.5 + t_g v0 30) + lead length 5 -->
    <vehicle id="lead" type="leadCar" route="highway" depart="0" departLane="0" departPos="255" departSpeed="20" insertionChecks="none"/>
</routes>
