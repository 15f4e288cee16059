<?xml version="1.0" encoding="UTF-8"?>
<!-- Hard-braking lead (docs/safety.md section 5): steady following at 20 m/s, x0 = [0, 0, 0]; from t = 2 s the lead brakes at 6 m/s^2 to standstill (cycles/brake6.csv).
     Run it the way the study does:   sumo-acc sumo, with this file (routes/brake6.rou.xml) as its route
     See it in SUMO's GUI:            sumo-gui, with networks/constant.sumocfg (the constant-speed lead; the network is the same) as its configuration
     (in sumo-gui alone SUMO drives every vehicle: the ego by its own ACC model, i.e. the
     sumo-acc baseline; sumo-acc replaces that with the chosen controller and plant)
     The <param> entries are the study's extras; SUMO ignores them (see sumo_acc/traffic/scenario.py). -->
<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <!-- The ego: minGap = the standstill distance d0, tau = the time gap t_g (SUMO's ACC model),
         accel / decel = u_max / -u_min. -->
    <vType id="egoCar" carFollowModel="ACC" tau="1.0" minGap="2.5" length="4.5" accel="2.0" decel="3.0"
           emergencyDecel="9.0" maxSpeed="40.0" speedDev="0" color="1,0,0"/>
    <!-- The lead: its length is b_(i-1) in the gap error. -->
    <vType id="leadCar" length="5.0" minGap="2.5" accel="4.0" decel="8.0" emergencyDecel="9.0"
           maxSpeed="40.0" sigma="0" speedDev="0" color="0,0,1"/>
    <route id="highway" edges="road"/>
    <vehicle id="ego" type="egoCar" route="highway" depart="0" departLane="0" departPos="50" departSpeed="20" insertionChecks="none">
        <param key="network" value="../networks/highway.net.xml"/>
        <param key="x0" value="0 0 0"/>
        <param key="sensorRange" value="250"/>
    </vehicle>
    <!-- lead front = ego front 50 + e0 0 + d0 2.5 + t_g v0 20 + lead length 5 -->
    <vehicle id="lead" type="leadCar" route="highway" depart="0" departLane="0" departPos="77.5" departSpeed="20" insertionChecks="none">
        <param key="cycle" value="brake6"/>
    </vehicle>
</routes>
