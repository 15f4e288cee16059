<?xml version="1.0" encoding="UTF-8"?>
<!-- Five followers driven by Plexe's CC model with its ACC controller in SUMO's own dynamics, at their equilibrium
     (bumper-to-bumper gap 22 m at 20 m/s) behind a lead that dips 2 m/s over 6 s (docs/platoons.md 6.4).
     Run: sumo_acc.platoon.sumo_native.native_platoon("routes/platoon5_native_plexe_acc.rou.xml"). -->
<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <vType id="follower" carFollowModel="CC" lanesCount="2" tau="1.0" minGap="2.5" length="4.5" accel="2.0" decel="3.0"
           emergencyDecel="9.0" maxSpeed="40.0" speedDev="0" color="1,0,0"/>
    <vType id="leadCar" carFollowModel="CC" lanesCount="2" tau="1.0" minGap="2.5" length="5.0" accel="4.0" decel="6.0"
           emergencyDecel="9.0" maxSpeed="40.0" speedDev="0" color="0,0,1"/>
    <route id="highway" edges="road"/>
    <vehicle id="lead" type="leadCar" route="highway" depart="0" departLane="0" departPos="333" departSpeed="20" insertionChecks="none">
        <param key="network" value="../networks/highway.net.xml"/>
        <param key="duration" value="40"/>
        <param key="disturbance" value="dip depth=2 start=5 length=6"/>
    </vehicle>
    <vehicle id="car1" type="follower" route="highway" depart="0" departLane="0" departPos="306" departSpeed="20" insertionChecks="none">
        <param key="plexe.controller" value="ACC"/>
        <param key="plexe.headway" value="1.0"/>
    </vehicle>
    <vehicle id="car2" type="follower" route="highway" depart="0" departLane="0" departPos="279.5" departSpeed="20" insertionChecks="none">
        <param key="plexe.controller" value="ACC"/>
        <param key="plexe.headway" value="1.0"/>
    </vehicle>
    <vehicle id="car3" type="follower" route="highway" depart="0" departLane="0" departPos="253" departSpeed="20" insertionChecks="none">
        <param key="plexe.controller" value="ACC"/>
        <param key="plexe.headway" value="1.0"/>
    </vehicle>
    <vehicle id="car4" type="follower" route="highway" depart="0" departLane="0" departPos="226.5" departSpeed="20" insertionChecks="none">
        <param key="plexe.controller" value="ACC"/>
        <param key="plexe.headway" value="1.0"/>
    </vehicle>
    <vehicle id="car5" type="follower" route="highway" depart="0" departLane="0" departPos="200" departSpeed="20" insertionChecks="none">
        <param key="plexe.controller" value="ACC"/>
        <param key="plexe.headway" value="1.0"/>
    </vehicle>
</routes>
