<?xml version="1.0" encoding="UTF-8"?>
<!-- A mixed platoon of five controlled cars (MPC, DRL, linear ACC with its own gains, SUMO's ACC on a delayed COM, linear CACC) plus a human IDM driver behind a lead that dips 4 m/s and recovers.
     Every vehicle with <param key="controller"> is controlled (ego first, then front to back by departPos):
     controller.FIELD and plant / plant.FIELD params set its controller's and plant's config fields
     (routes/README.md, "Platoons"); a vehicle without a controller param is SUMO's (a human driver,
     behind the last controlled car). The lead's "disturbance" param scripts its speed
     (docs/platoons.md section 6.1).
     Run it from Python: sumo_acc.traffic.platoon.sumo_platoon_episode("routes/platoon5_dip.rou.xml") -->
<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <vType id="egoCar" carFollowModel="ACC" tau="1.0" minGap="2.5" length="4.5" accel="2.0" decel="3.0"
           emergencyDecel="9.0" maxSpeed="40.0" speedDev="0" color="1,0,0"/>
    <vType id="human" carFollowModel="IDM" tau="1.2" minGap="2.5" length="4.5" accel="2.0" decel="3.0"
           emergencyDecel="9.0" maxSpeed="40.0" speedDev="0" sigma="0" color="0,1,0"/>
    <vType id="leadCar" length="5.0" minGap="2.5" accel="4.0" decel="6.0" emergencyDecel="9.0"
           maxSpeed="40.0" sigma="0" speedDev="0" color="0,0,1"/>
    <route id="highway" edges="road"/>
    <vehicle id="ego" type="egoCar" route="highway" depart="0" departLane="0" departPos="335" departSpeed="20" insertionChecks="none">
        <param key="network" value="../networks/highway.net.xml"/>
        <param key="x0" value="0 0 0"/>
        <param key="sensorRange" value="250"/>
        <param key="duration" value="30"/>
        <param key="controller" value="mpc"/>
        <param key="controller.horizon" value="5"/>
    </vehicle>
    <!-- followers 27 m apart: d0 2.5 + t_g v 20 + the car ahead's length 4.5 -->
    <vehicle id="car2" type="egoCar" route="highway" depart="0" departLane="0" departPos="308" departSpeed="20" insertionChecks="none">
        <param key="controller" value="drl"/>
    </vehicle>
    <vehicle id="car3" type="egoCar" route="highway" depart="0" departLane="0" departPos="281" departSpeed="20" insertionChecks="none">
        <param key="controller" value="linear"/>
        <param key="controller.k_e" value="0.2"/>
        <param key="controller.k_v" value="1.0"/>
    </vehicle>
    <vehicle id="car4" type="egoCar" route="highway" depart="0" departLane="0" departPos="254" departSpeed="20" insertionChecks="none">
        <param key="controller" value="sumo-acc"/>
        <param key="plant" value="com"/>
        <param key="plant.delay" value="0.2"/>
    </vehicle>
    <vehicle id="car5" type="egoCar" route="highway" depart="0" departLane="0" departPos="227" departSpeed="20" insertionChecks="none">
        <param key="controller" value="linear-cacc"/>
    </vehicle>
    <!-- human drivers (SUMO's IDM) behind the last controlled car -->
    <vehicle id="human6" type="human" route="highway" depart="0" departLane="0" departPos="200" departSpeed="20" insertionChecks="none"/>
    <!-- lead front = ego front + d0 2.5 + t_g v0 20 + lead length 5 (x0 = 0) -->
    <vehicle id="lead" type="leadCar" route="highway" depart="0" departLane="0" departPos="362.5" departSpeed="20" insertionChecks="none">
        <param key="disturbance" value="dip depth=4 start=5 length=6"/>
    </vehicle>
</routes>
