<?xml version="1.0" encoding="UTF-8"?>
<!-- A mixed platoon of twenty controlled cars (MPC, DRL, linear ACC, SUMO's ACC, linear CACC in turn) plus a human IDM driver behind a lead that brakes from 20 to 14 m/s at 2 m/s^2.
     Every vehicle with <param key="controller"> is controlled (ego first, then front to back by departPos):
     controller.FIELD and plant / plant.FIELD params set its controller's and plant's config fields
     (routes/README.md, "Platoons"); a vehicle without a controller param is SUMO's (a human driver,
     behind the last controlled car). The lead's "disturbance" param scripts its speed
     (docs/platoons.md section 6.1).
     Run it from Python: sumo_acc.traffic.platoon.sumo_platoon_episode("routes/platoon20_brake.rou.xml") -->
<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <vType id="egoCar" carFollowModel="ACC" tau="1.0" minGap="2.5" length="4.5" accel="2.0" decel="3.0"
           emergencyDecel="9.0" maxSpeed="40.0" speedDev="0" color="1,0,0"/>
    <vType id="human" carFollowModel="IDM" tau="1.2" minGap="2.5" length="4.5" accel="2.0" decel="3.0"
           emergencyDecel="9.0" maxSpeed="40.0" speedDev="0" sigma="0" color="0,1,0"/>
    <vType id="leadCar" length="5.0" minGap="2.5" accel="4.0" decel="6.0" emergencyDecel="9.0"
           maxSpeed="40.0" sigma="0" speedDev="0" color="0,0,1"/>
    <route id="highway" edges="road"/>
    <vehicle id="ego" type="egoCar" route="highway" depart="0" departLane="0" departPos="740" departSpeed="20" insertionChecks="none">
        <param key="network" value="../networks/highway.net.xml"/>
        <param key="x0" value="0 0 0"/>
        <param key="sensorRange" value="250"/>
        <param key="duration" value="40"/>
        <param key="controller" value="mpc"/>
    </vehicle>
    <!-- followers 27 m apart: d0 2.5 + t_g v 20 + the car ahead's length 4.5 -->
    <vehicle id="car2" type="egoCar" route="highway" depart="0" departLane="0" departPos="713" departSpeed="20" insertionChecks="none">
        <param key="controller" value="drl"/>
    </vehicle>
    <vehicle id="car3" type="egoCar" route="highway" depart="0" departLane="0" departPos="686" departSpeed="20" insertionChecks="none">
        <param key="controller" value="linear"/>
    </vehicle>
    <vehicle id="car4" type="egoCar" route="highway" depart="0" departLane="0" departPos="659" departSpeed="20" insertionChecks="none">
        <param key="controller" value="sumo-acc"/>
    </vehicle>
    <vehicle id="car5" type="egoCar" route="highway" depart="0" departLane="0" departPos="632" departSpeed="20" insertionChecks="none">
        <param key="controller" value="linear-cacc"/>
    </vehicle>
    <vehicle id="car6" type="egoCar" route="highway" depart="0" departLane="0" departPos="605" departSpeed="20" insertionChecks="none">
        <param key="controller" value="mpc"/>
    </vehicle>
    <vehicle id="car7" type="egoCar" route="highway" depart="0" departLane="0" departPos="578" departSpeed="20" insertionChecks="none">
        <param key="controller" value="drl"/>
    </vehicle>
    <vehicle id="car8" type="egoCar" route="highway" depart="0" departLane="0" departPos="551" departSpeed="20" insertionChecks="none">
        <param key="controller" value="linear"/>
    </vehicle>
    <vehicle id="car9" type="egoCar" route="highway" depart="0" departLane="0" departPos="524" departSpeed="20" insertionChecks="none">
        <param key="controller" value="sumo-acc"/>
    </vehicle>
    <vehicle id="car10" type="egoCar" route="highway" depart="0" departLane="0" departPos="497" departSpeed="20" insertionChecks="none">
        <param key="controller" value="linear-cacc"/>
    </vehicle>
    <vehicle id="car11" type="egoCar" route="highway" depart="0" departLane="0" departPos="470" departSpeed="20" insertionChecks="none">
        <param key="controller" value="mpc"/>
    </vehicle>
    <vehicle id="car12" type="egoCar" route="highway" depart="0" departLane="0" departPos="443" departSpeed="20" insertionChecks="none">
        <param key="controller" value="drl"/>
    </vehicle>
    <vehicle id="car13" type="egoCar" route="highway" depart="0" departLane="0" departPos="416" departSpeed="20" insertionChecks="none">
        <param key="controller" value="linear"/>
    </vehicle>
    <vehicle id="car14" type="egoCar" route="highway" depart="0" departLane="0" departPos="389" departSpeed="20" insertionChecks="none">
        <param key="controller" value="sumo-acc"/>
    </vehicle>
    <vehicle id="car15" type="egoCar" route="highway" depart="0" departLane="0" departPos="362" departSpeed="20" insertionChecks="none">
        <param key="controller" value="linear-cacc"/>
    </vehicle>
    <vehicle id="car16" type="egoCar" route="highway" depart="0" departLane="0" departPos="335" departSpeed="20" insertionChecks="none">
        <param key="controller" value="mpc"/>
    </vehicle>
    <vehicle id="car17" type="egoCar" route="highway" depart="0" departLane="0" departPos="308" departSpeed="20" insertionChecks="none">
        <param key="controller" value="drl"/>
    </vehicle>
    <vehicle id="car18" type="egoCar" route="highway" depart="0" departLane="0" departPos="281" departSpeed="20" insertionChecks="none">
        <param key="controller" value="linear"/>
    </vehicle>
    <vehicle id="car19" type="egoCar" route="highway" depart="0" departLane="0" departPos="254" departSpeed="20" insertionChecks="none">
        <param key="controller" value="sumo-acc"/>
    </vehicle>
    <vehicle id="car20" type="egoCar" route="highway" depart="0" departLane="0" departPos="227" departSpeed="20" insertionChecks="none">
        <param key="controller" value="linear-cacc"/>
    </vehicle>
    <!-- human drivers (SUMO's IDM) behind the last controlled car -->
    <vehicle id="human21" type="human" route="highway" depart="0" departLane="0" departPos="200" departSpeed="20" insertionChecks="none"/>
    <!-- lead front = ego front + d0 2.5 + t_g v0 20 + lead length 5 (x0 = 0) -->
    <vehicle id="lead" type="leadCar" route="highway" depart="0" departLane="0" departPos="767.5" departSpeed="20" insertionChecks="none">
        <param key="disturbance" value="brake depth=6 start=5 length=3"/>
    </vehicle>
</routes>
