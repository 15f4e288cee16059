<?xml version="1.0" encoding="UTF-8"?>
<!-- Mixed traffic with real lane changes (docs/traffic.md "Mixed traffic"): five controlled cars (linear ACC)
     in the left lane (road_1) of the 20 km highway behind a lead at 25 m/s that yields (SUMO brakes it for a
     car cutting in), for 10 minutes. The right lane (road_0) carries human drivers (Krauss, LC2013, desired
     speed 28 m/s +- 10 %) and trucks (23 m/s, every third vehicle) placed every 30 m over its first 4 km
     at t = 0, plus a flow of 3000 veh/h from its start. Humans caught behind a truck change into the
     platoon's lane by SUMO's own speed-gain decisions (lcAssertive 5: they accept a fifth of the safe gap,
     lcOvertakeRight 1: they also pass on the right) and keep right again after the truck: every such
     move changes a controlled car's leader. The controlled cars keep their lane. SUMO's seed is the
     episode's (its draws of the humans' desired speeds and dawdling). Density and leader changes:
     benchmarks/platoon_traffic.py. -->
<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <vType id="egoCar" carFollowModel="ACC" tau="1.0" minGap="2.5" length="4.5" accel="2.0" decel="3.0"
           emergencyDecel="9.0" maxSpeed="40.0" speedDev="0" color="1,0,0"/>
    <vType id="leadCar" length="5.0" minGap="2.5" accel="4.0" decel="6.0" emergencyDecel="9.0"
           maxSpeed="40.0" sigma="0" speedDev="0" color="0,0,1"/>
    <vType id="human" carFollowModel="Krauss" sigma="0.2" length="5.0" minGap="2.5"
           accel="2.6" decel="3.0" emergencyDecel="9.0" maxSpeed="40.0" speedFactor="0.7" speedDev="0.1"
           laneChangeModel="LC2013" lcAssertive="5" lcSpeedGain="10" lcOvertakeRight="1" color="1,1,0"/>
    <vType id="truck" vClass="truck" carFollowModel="Krauss" sigma="0.5" length="12.0" minGap="2.5"
           accel="1.0" decel="4.0" emergencyDecel="9.0" maxSpeed="23" speedDev="0.05"
           laneChangeModel="LC2013" lcKeepRight="10" color="0.5,0.5,0.5"/>
    <route id="highway" edges="road"/>
    <vehicle id="ego" type="egoCar" route="highway" depart="0" departLane="1" departPos="1500" departSpeed="25.0" insertionChecks="none">
        <param key="network" value="../networks/highway.net.xml"/>
        <param key="x0" value="0 0 0"/>
        <param key="duration" value="600"/>
        <param key="controller" value="linear"/>
    </vehicle>
    <vehicle id="car2" type="egoCar" route="highway" depart="0" departLane="1" departPos="1468" departSpeed="25.0" insertionChecks="none">
        <param key="controller" value="linear"/>
    </vehicle>
    <vehicle id="car3" type="egoCar" route="highway" depart="0" departLane="1" departPos="1436" departSpeed="25.0" insertionChecks="none">
        <param key="controller" value="linear"/>
    </vehicle>
    <vehicle id="car4" type="egoCar" route="highway" depart="0" departLane="1" departPos="1404" departSpeed="25.0" insertionChecks="none">
        <param key="controller" value="linear"/>
    </vehicle>
    <vehicle id="car5" type="egoCar" route="highway" depart="0" departLane="1" departPos="1372" departSpeed="25.0" insertionChecks="none">
        <param key="controller" value="linear"/>
    </vehicle>
    <vehicle id="lead" type="leadCar" route="highway" depart="0" departLane="1" departPos="1532.5" departSpeed="25.0" insertionChecks="none">
        <param key="yield" value="true"/>
    </vehicle>
    <vehicle id="h133" type="human" route="highway" depart="0" departLane="0" departPos="3990" departSpeed="20"/>
    <vehicle id="h132" type="truck" route="highway" depart="0" departLane="0" departPos="3960" departSpeed="20"/>
    <vehicle id="h131" type="human" route="highway" depart="0" departLane="0" departPos="3930" departSpeed="20"/>
    <vehicle id="h130" type="human" route="highway" depart="0" departLane="0" departPos="3900" departSpeed="20"/>
    <vehicle id="h129" type="truck" route="highway" depart="0" departLane="0" departPos="3870" departSpeed="20"/>
    <vehicle id="h128" type="human" route="highway" depart="0" departLane="0" departPos="3840" departSpeed="20"/>
    <vehicle id="h127" type="human" route="highway" depart="0" departLane="0" departPos="3810" departSpeed="20"/>
    <vehicle id="h126" type="truck" route="highway" depart="0" departLane="0" departPos="3780" departSpeed="20"/>
    <vehicle id="h125" type="human" route="highway" depart="0" departLane="0" departPos="3750" departSpeed="20"/>
    <vehicle id="h124" type="human" route="highway" depart="0" departLane="0" departPos="3720" departSpeed="20"/>
    <vehicle id="h123" type="truck" route="highway" depart="0" departLane="0" departPos="3690" departSpeed="20"/>
    <vehicle id="h122" type="human" route="highway" depart="0" departLane="0" departPos="3660" departSpeed="20"/>
    <vehicle id="h121" type="human" route="highway" depart="0" departLane="0" departPos="3630" departSpeed="20"/>
    <vehicle id="h120" type="truck" route="highway" depart="0" departLane="0" departPos="3600" departSpeed="20"/>
    <vehicle id="h119" type="human" route="highway" depart="0" departLane="0" departPos="3570" departSpeed="20"/>
    <vehicle id="h118" type="human" route="highway" depart="0" departLane="0" departPos="3540" departSpeed="20"/>
    <vehicle id="h117" type="truck" route="highway" depart="0" departLane="0" departPos="3510" departSpeed="20"/>
    <vehicle id="h116" type="human" route="highway" depart="0" departLane="0" departPos="3480" departSpeed="20"/>
    <vehicle id="h115" type="human" route="highway" depart="0" departLane="0" departPos="3450" departSpeed="20"/>
    <vehicle id="h114" type="truck" route="highway" depart="0" departLane="0" departPos="3420" departSpeed="20"/>
    <vehicle id="h113" type="human" route="highway" depart="0" departLane="0" departPos="3390" departSpeed="20"/>
    <vehicle id="h112" type="human" route="highway" depart="0" departLane="0" departPos="3360" departSpeed="20"/>
    <vehicle id="h111" type="truck" route="highway" depart="0" departLane="0" departPos="3330" departSpeed="20"/>
    <vehicle id="h110" type="human" route="highway" depart="0" departLane="0" departPos="3300" departSpeed="20"/>
    <vehicle id="h109" type="human" route="highway" depart="0" departLane="0" departPos="3270" departSpeed="20"/>
    <vehicle id="h108" type="truck" route="highway" depart="0" departLane="0" departPos="3240" departSpeed="20"/>
    <vehicle id="h107" type="human" route="highway" depart="0" departLane="0" departPos="3210" departSpeed="20"/>
    <vehicle id="h106" type="human" route="highway" depart="0" departLane="0" departPos="3180" departSpeed="20"/>
    <vehicle id="h105" type="truck" route="highway" depart="0" departLane="0" departPos="3150" departSpeed="20"/>
    <vehicle id="h104" type="human" route="highway" depart="0" departLane="0" departPos="3120" departSpeed="20"/>
    <vehicle id="h103" type="human" route="highway" depart="0" departLane="0" departPos="3090" departSpeed="20"/>
    <vehicle id="h102" type="truck" route="highway" depart="0" departLane="0" departPos="3060" departSpeed="20"/>
    <vehicle id="h101" type="human" route="highway" depart="0" departLane="0" departPos="3030" departSpeed="20"/>
    <vehicle id="h100" type="human" route="highway" depart="0" departLane="0" departPos="3000" departSpeed="20"/>
    <vehicle id="h99" type="truck" route="highway" depart="0" departLane="0" departPos="2970" departSpeed="20"/>
    <vehicle id="h98" type="human" route="highway" depart="0" departLane="0" departPos="2940" departSpeed="20"/>
    <vehicle id="h97" type="human" route="highway" depart="0" departLane="0" departPos="2910" departSpeed="20"/>
    <vehicle id="h96" type="truck" route="highway" depart="0" departLane="0" departPos="2880" departSpeed="20"/>
    <vehicle id="h95" type="human" route="highway" depart="0" departLane="0" departPos="2850" departSpeed="20"/>
    <vehicle id="h94" type="human" route="highway" depart="0" departLane="0" departPos="2820" departSpeed="20"/>
    <vehicle id="h93" type="truck" route="highway" depart="0" departLane="0" departPos="2790" departSpeed="20"/>
    <vehicle id="h92" type="human" route="highway" depart="0" departLane="0" departPos="2760" departSpeed="20"/>
    <vehicle id="h91" type="human" route="highway" depart="0" departLane="0" departPos="2730" departSpeed="20"/>
    <vehicle id="h90" type="truck" route="highway" depart="0" departLane="0" departPos="2700" departSpeed="20"/>
    <vehicle id="h89" type="human" route="highway" depart="0" departLane="0" departPos="2670" departSpeed="20"/>
    <vehicle id="h88" type="human" route="highway" depart="0" departLane="0" departPos="2640" departSpeed="20"/>
    <vehicle id="h87" type="truck" route="highway" depart="0" departLane="0" departPos="2610" departSpeed="20"/>
    <vehicle id="h86" type="human" route="highway" depart="0" departLane="0" departPos="2580" departSpeed="20"/>
    <vehicle id="h85" type="human" route="highway" depart="0" departLane="0" departPos="2550" departSpeed="20"/>
    <vehicle id="h84" type="truck" route="highway" depart="0" departLane="0" departPos="2520" departSpeed="20"/>
    <vehicle id="h83" type="human" route="highway" depart="0" departLane="0" departPos="2490" departSpeed="20"/>
    <vehicle id="h82" type="human" route="highway" depart="0" departLane="0" departPos="2460" departSpeed="20"/>
    <vehicle id="h81" type="truck" route="highway" depart="0" departLane="0" departPos="2430" departSpeed="20"/>
    <vehicle id="h80" type="human" route="highway" depart="0" departLane="0" departPos="2400" departSpeed="20"/>
    <vehicle id="h79" type="human" route="highway" depart="0" departLane="0" departPos="2370" departSpeed="20"/>
    <vehicle id="h78" type="truck" route="highway" depart="0" departLane="0" departPos="2340" departSpeed="20"/>
    <vehicle id="h77" type="human" route="highway" depart="0" departLane="0" departPos="2310" departSpeed="20"/>
    <vehicle id="h76" type="human" route="highway" depart="0" departLane="0" departPos="2280" departSpeed="20"/>
    <vehicle id="h75" type="truck" route="highway" depart="0" departLane="0" departPos="2250" departSpeed="20"/>
    <vehicle id="h74" type="human" route="highway" depart="0" departLane="0" departPos="2220" departSpeed="20"/>
    <vehicle id="h73" type="human" route="highway" depart="0" departLane="0" departPos="2190" departSpeed="20"/>
    <vehicle id="h72" type="truck" route="highway" depart="0" departLane="0" departPos="2160" departSpeed="20"/>
    <vehicle id="h71" type="human" route="highway" depart="0" departLane="0" departPos="2130" departSpeed="20"/>
    <vehicle id="h70" type="human" route="highway" depart="0" departLane="0" departPos="2100" departSpeed="20"/>
    <vehicle id="h69" type="truck" route="highway" depart="0" departLane="0" departPos="2070" departSpeed="20"/>
    <vehicle id="h68" type="human" route="highway" depart="0" departLane="0" departPos="2040" departSpeed="20"/>
    <vehicle id="h67" type="human" route="highway" depart="0" departLane="0" departPos="2010" departSpeed="20"/>
    <vehicle id="h66" type="truck" route="highway" depart="0" departLane="0" departPos="1980" departSpeed="20"/>
    <vehicle id="h65" type="human" route="highway" depart="0" departLane="0" departPos="1950" departSpeed="20"/>
    <vehicle id="h64" type="human" route="highway" depart="0" departLane="0" departPos="1920" departSpeed="20"/>
    <vehicle id="h63" type="truck" route="highway" depart="0" departLane="0" departPos="1890" departSpeed="20"/>
    <vehicle id="h62" type="human" route="highway" depart="0" departLane="0" departPos="1860" departSpeed="20"/>
    <vehicle id="h61" type="human" route="highway" depart="0" departLane="0" departPos="1830" departSpeed="20"/>
    <vehicle id="h60" type="truck" route="highway" depart="0" departLane="0" departPos="1800" departSpeed="20"/>
    <vehicle id="h59" type="human" route="highway" depart="0" departLane="0" departPos="1770" departSpeed="20"/>
    <vehicle id="h58" type="human" route="highway" depart="0" departLane="0" departPos="1740" departSpeed="20"/>
    <vehicle id="h57" type="truck" route="highway" depart="0" departLane="0" departPos="1710" departSpeed="20"/>
    <vehicle id="h56" type="human" route="highway" depart="0" departLane="0" departPos="1680" departSpeed="20"/>
    <vehicle id="h55" type="human" route="highway" depart="0" departLane="0" departPos="1650" departSpeed="20"/>
    <vehicle id="h54" type="truck" route="highway" depart="0" departLane="0" departPos="1620" departSpeed="20"/>
    <vehicle id="h53" type="human" route="highway" depart="0" departLane="0" departPos="1590" departSpeed="20"/>
    <vehicle id="h52" type="human" route="highway" depart="0" departLane="0" departPos="1560" departSpeed="20"/>
    <vehicle id="h51" type="truck" route="highway" depart="0" departLane="0" departPos="1530" departSpeed="20"/>
    <vehicle id="h50" type="human" route="highway" depart="0" departLane="0" departPos="1500" departSpeed="20"/>
    <vehicle id="h49" type="human" route="highway" depart="0" departLane="0" departPos="1470" departSpeed="20"/>
    <vehicle id="h48" type="truck" route="highway" depart="0" departLane="0" departPos="1440" departSpeed="20"/>
    <vehicle id="h47" type="human" route="highway" depart="0" departLane="0" departPos="1410" departSpeed="20"/>
    <vehicle id="h46" type="human" route="highway" depart="0" departLane="0" departPos="1380" departSpeed="20"/>
    <vehicle id="h45" type="truck" route="highway" depart="0" departLane="0" departPos="1350" departSpeed="20"/>
    <vehicle id="h44" type="human" route="highway" depart="0" departLane="0" departPos="1320" departSpeed="20"/>
    <vehicle id="h43" type="human" route="highway" depart="0" departLane="0" departPos="1290" departSpeed="20"/>
    <vehicle id="h42" type="truck" route="highway" depart="0" departLane="0" departPos="1260" departSpeed="20"/>
    <vehicle id="h41" type="human" route="highway" depart="0" departLane="0" departPos="1230" departSpeed="20"/>
    <vehicle id="h40" type="human" route="highway" depart="0" departLane="0" departPos="1200" departSpeed="20"/>
    <vehicle id="h39" type="truck" route="highway" depart="0" departLane="0" departPos="1170" departSpeed="20"/>
    <vehicle id="h38" type="human" route="highway" depart="0" departLane="0" departPos="1140" departSpeed="20"/>
    <vehicle id="h37" type="human" route="highway" depart="0" departLane="0" departPos="1110" departSpeed="20"/>
    <vehicle id="h36" type="truck" route="highway" depart="0" departLane="0" departPos="1080" departSpeed="20"/>
    <vehicle id="h35" type="human" route="highway" depart="0" departLane="0" departPos="1050" departSpeed="20"/>
    <vehicle id="h34" type="human" route="highway" depart="0" departLane="0" departPos="1020" departSpeed="20"/>
    <vehicle id="h33" type="truck" route="highway" depart="0" departLane="0" departPos="990" departSpeed="20"/>
    <vehicle id="h32" type="human" route="highway" depart="0" departLane="0" departPos="960" departSpeed="20"/>
    <vehicle id="h31" type="human" route="highway" depart="0" departLane="0" departPos="930" departSpeed="20"/>
    <vehicle id="h30" type="truck" route="highway" depart="0" departLane="0" departPos="900" departSpeed="20"/>
    <vehicle id="h29" type="human" route="highway" depart="0" departLane="0" departPos="870" departSpeed="20"/>
    <vehicle id="h28" type="human" route="highway" depart="0" departLane="0" departPos="840" departSpeed="20"/>
    <vehicle id="h27" type="truck" route="highway" depart="0" departLane="0" departPos="810" departSpeed="20"/>
    <vehicle id="h26" type="human" route="highway" depart="0" departLane="0" departPos="780" departSpeed="20"/>
    <vehicle id="h25" type="human" route="highway" depart="0" departLane="0" departPos="750" departSpeed="20"/>
    <vehicle id="h24" type="truck" route="highway" depart="0" departLane="0" departPos="720" departSpeed="20"/>
    <vehicle id="h23" type="human" route="highway" depart="0" departLane="0" departPos="690" departSpeed="20"/>
    <vehicle id="h22" type="human" route="highway" depart="0" departLane="0" departPos="660" departSpeed="20"/>
    <vehicle id="h21" type="truck" route="highway" depart="0" departLane="0" departPos="630" departSpeed="20"/>
    <vehicle id="h20" type="human" route="highway" depart="0" departLane="0" departPos="600" departSpeed="20"/>
    <vehicle id="h19" type="human" route="highway" depart="0" departLane="0" departPos="570" departSpeed="20"/>
    <vehicle id="h18" type="truck" route="highway" depart="0" departLane="0" departPos="540" departSpeed="20"/>
    <vehicle id="h17" type="human" route="highway" depart="0" departLane="0" departPos="510" departSpeed="20"/>
    <vehicle id="h16" type="human" route="highway" depart="0" departLane="0" departPos="480" departSpeed="20"/>
    <vehicle id="h15" type="truck" route="highway" depart="0" departLane="0" departPos="450" departSpeed="20"/>
    <vehicle id="h14" type="human" route="highway" depart="0" departLane="0" departPos="420" departSpeed="20"/>
    <vehicle id="h13" type="human" route="highway" depart="0" departLane="0" departPos="390" departSpeed="20"/>
    <vehicle id="h12" type="truck" route="highway" depart="0" departLane="0" departPos="360" departSpeed="20"/>
    <vehicle id="h11" type="human" route="highway" depart="0" departLane="0" departPos="330" departSpeed="20"/>
    <vehicle id="h10" type="human" route="highway" depart="0" departLane="0" departPos="300" departSpeed="20"/>
    <vehicle id="h9" type="truck" route="highway" depart="0" departLane="0" departPos="270" departSpeed="20"/>
    <vehicle id="h8" type="human" route="highway" depart="0" departLane="0" departPos="240" departSpeed="20"/>
    <vehicle id="h7" type="human" route="highway" depart="0" departLane="0" departPos="210" departSpeed="20"/>
    <vehicle id="h6" type="truck" route="highway" depart="0" departLane="0" departPos="180" departSpeed="20"/>
    <vehicle id="h5" type="human" route="highway" depart="0" departLane="0" departPos="150" departSpeed="20"/>
    <vehicle id="h4" type="human" route="highway" depart="0" departLane="0" departPos="120" departSpeed="20"/>
    <vehicle id="h3" type="truck" route="highway" depart="0" departLane="0" departPos="90" departSpeed="20"/>
    <vehicle id="h2" type="human" route="highway" depart="0" departLane="0" departPos="60" departSpeed="20"/>
    <vehicle id="h1" type="human" route="highway" depart="0" departLane="0" departPos="30" departSpeed="20"/>
    <vehicle id="h0" type="truck" route="highway" depart="0" departLane="0" departPos="0" departSpeed="20"/>
    <flow id="hf" type="human" route="highway" begin="0" end="600" vehsPerHour="3000" departLane="0" departSpeed="desired"/>
</routes>
