<?xml version="1.0" encoding="UTF-8"?>
<!-- Mixed traffic with at least 3 leader changes for every controlled car in every seed (docs/traffic.md
     "Mixed traffic"): five controlled cars (linear ACC) in the right lane of networks/onramps.net.xml (a
     two-lane motorway with an on-ramp every 1 km) behind a lead at 25 m/s that yields, for 10 minutes over
     15 km, so the platoon passes fifteen merges. Each ramp releases human drivers (Krauss, sigma 0.2, decel
     3 m/s^2 as the controlled cars' u_min, LC2013 with lcAssertive 5, desired speed 33.33 m/s x normc(1,
     0.1) within [0.85, 1.2]) at random (Poisson, 1200 veh/h) who must leave the 300 m acceleration lane
     into the platoon's lane: where a ramp car is when the platoon comes by is random, so every gap, the
     one between lead and ego included, is as likely to be cut into as any other. Merged humans then pass on the
     left (another leader change). Ramp k's flow runs from 25 s before the platoon's front reaches its merge
     zone (at 25 m/s) to 15 s after the rear has left it: cars released earlier drive ahead, faster than the
     platoon, and never meet it. Behind and beside the platoon at t = 0: 39 humans every 80 m over the first
     1.7 km (17 in the right lane behind car5, 22 in the left lane), and a flow of 900 veh/h from the road's
     start. Nothing is scripted; the controlled cars keep their lane (m<k> lane 0, z<k> lane 1). Leader
     changes per car: benchmarks/platoon_traffic.py. -->
<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <vType id="egoCar" carFollowModel="ACC" tau="1.0" minGap="2.5" length="4.5" accel="2.0" decel="3.0"
           emergencyDecel="9.0" maxSpeed="40.0" speedDev="0" color="1,0,0"/>
    <vType id="leadCar" length="5.0" minGap="2.5" accel="4.0" decel="6.0" emergencyDecel="9.0"
           maxSpeed="40.0" sigma="0" speedDev="0" color="0,0,1"/>
    <vType id="human" carFollowModel="Krauss" sigma="0.2" tau="1.0" length="5.0" minGap="2.5"
           accel="2.6" decel="3.0" emergencyDecel="9.0" maxSpeed="40.0" speedFactor="normc(1.0,0.1,0.85,1.2)"
           laneChangeModel="LC2013" lcAssertive="5" color="1,1,0"/>
    <route id="main" edges="m0 z1 m1 z2 m2 z3 m3 z4 m4 z5 m5 z6 m6 z7 m7 z8 m8 z9 m9 z10 m10 z11 m11 z12 m12 z13 m13 z14 m14 z15 m15 z16 m16"/>
    <route id="ramp1" edges="ramp1 z1 m1 z2 m2 z3 m3 z4 m4 z5 m5 z6 m6 z7 m7 z8 m8 z9 m9 z10 m10 z11 m11 z12 m12 z13 m13 z14 m14 z15 m15 z16 m16"/>
    <route id="ramp2" edges="ramp2 z2 m2 z3 m3 z4 m4 z5 m5 z6 m6 z7 m7 z8 m8 z9 m9 z10 m10 z11 m11 z12 m12 z13 m13 z14 m14 z15 m15 z16 m16"/>
    <route id="ramp3" edges="ramp3 z3 m3 z4 m4 z5 m5 z6 m6 z7 m7 z8 m8 z9 m9 z10 m10 z11 m11 z12 m12 z13 m13 z14 m14 z15 m15 z16 m16"/>
    <route id="ramp4" edges="ramp4 z4 m4 z5 m5 z6 m6 z7 m7 z8 m8 z9 m9 z10 m10 z11 m11 z12 m12 z13 m13 z14 m14 z15 m15 z16 m16"/>
    <route id="ramp5" edges="ramp5 z5 m5 z6 m6 z7 m7 z8 m8 z9 m9 z10 m10 z11 m11 z12 m12 z13 m13 z14 m14 z15 m15 z16 m16"/>
    <route id="ramp6" edges="ramp6 z6 m6 z7 m7 z8 m8 z9 m9 z10 m10 z11 m11 z12 m12 z13 m13 z14 m14 z15 m15 z16 m16"/>
    <route id="ramp7" edges="ramp7 z7 m7 z8 m8 z9 m9 z10 m10 z11 m11 z12 m12 z13 m13 z14 m14 z15 m15 z16 m16"/>
    <route id="ramp8" edges="ramp8 z8 m8 z9 m9 z10 m10 z11 m11 z12 m12 z13 m13 z14 m14 z15 m15 z16 m16"/>
    <route id="ramp9" edges="ramp9 z9 m9 z10 m10 z11 m11 z12 m12 z13 m13 z14 m14 z15 m15 z16 m16"/>
    <route id="ramp10" edges="ramp10 z10 m10 z11 m11 z12 m12 z13 m13 z14 m14 z15 m15 z16 m16"/>
    <route id="ramp11" edges="ramp11 z11 m11 z12 m12 z13 m13 z14 m14 z15 m15 z16 m16"/>
    <route id="ramp12" edges="ramp12 z12 m12 z13 m13 z14 m14 z15 m15 z16 m16"/>
    <route id="ramp13" edges="ramp13 z13 m13 z14 m14 z15 m15 z16 m16"/>
    <route id="ramp14" edges="ramp14 z14 m14 z15 m15 z16 m16"/>
    <route id="ramp15" edges="ramp15 z15 m15 z16 m16"/>
    <route id="ramp16" edges="ramp16 z16 m16"/>
    <vehicle id="ego" type="egoCar" route="main" depart="0" departLane="0" departPos="1500" departSpeed="25.0" insertionChecks="none">
        <param key="network" value="../networks/onramps.net.xml"/>
        <param key="x0" value="0 0 0"/>
        <param key="duration" value="600"/>
        <param key="controller" value="linear"/>
    </vehicle>
    <vehicle id="car2" type="egoCar" route="main" depart="0" departLane="0" departPos="1468" departSpeed="25.0" insertionChecks="none">
        <param key="controller" value="linear"/>
    </vehicle>
    <vehicle id="car3" type="egoCar" route="main" depart="0" departLane="0" departPos="1436" departSpeed="25.0" insertionChecks="none">
        <param key="controller" value="linear"/>
    </vehicle>
    <vehicle id="car4" type="egoCar" route="main" depart="0" departLane="0" departPos="1404" departSpeed="25.0" insertionChecks="none">
        <param key="controller" value="linear"/>
    </vehicle>
    <vehicle id="car5" type="egoCar" route="main" depart="0" departLane="0" departPos="1372" departSpeed="25.0" insertionChecks="none">
        <param key="controller" value="linear"/>
    </vehicle>
    <vehicle id="lead" type="leadCar" route="main" depart="0" departLane="0" departPos="1532.5" departSpeed="25.0" insertionChecks="none">
        <param key="yield" value="true"/>
    </vehicle>
    <vehicle id="h0" type="human" route="main" depart="0" departLane="1" departPos="1700" departSpeed="25"/>
    <vehicle id="h1" type="human" route="main" depart="0" departLane="1" departPos="1620" departSpeed="25"/>
    <vehicle id="h2" type="human" route="main" depart="0" departLane="1" departPos="1540" departSpeed="25"/>
    <vehicle id="h3" type="human" route="main" depart="0" departLane="1" departPos="1460" departSpeed="25"/>
    <vehicle id="h4" type="human" route="main" depart="0" departLane="1" departPos="1380" departSpeed="25"/>
    <vehicle id="h5" type="human" route="main" depart="0" departLane="0" departPos="1330" departSpeed="25"/>
    <vehicle id="h6" type="human" route="main" depart="0" departLane="1" departPos="1300" departSpeed="25"/>
    <vehicle id="h7" type="human" route="main" depart="0" departLane="0" departPos="1250" departSpeed="25"/>
    <vehicle id="h8" type="human" route="main" depart="0" departLane="1" departPos="1220" departSpeed="25"/>
    <vehicle id="h9" type="human" route="main" depart="0" departLane="0" departPos="1170" departSpeed="25"/>
    <vehicle id="h10" type="human" route="main" depart="0" departLane="1" departPos="1140" departSpeed="25"/>
    <vehicle id="h11" type="human" route="main" depart="0" departLane="0" departPos="1090" departSpeed="25"/>
    <vehicle id="h12" type="human" route="main" depart="0" departLane="1" departPos="1060" departSpeed="25"/>
    <vehicle id="h13" type="human" route="main" depart="0" departLane="0" departPos="1010" departSpeed="25"/>
    <vehicle id="h14" type="human" route="main" depart="0" departLane="1" departPos="980" departSpeed="25"/>
    <vehicle id="h15" type="human" route="main" depart="0" departLane="0" departPos="930" departSpeed="25"/>
    <vehicle id="h16" type="human" route="main" depart="0" departLane="1" departPos="900" departSpeed="25"/>
    <vehicle id="h17" type="human" route="main" depart="0" departLane="0" departPos="850" departSpeed="25"/>
    <vehicle id="h18" type="human" route="main" depart="0" departLane="1" departPos="820" departSpeed="25"/>
    <vehicle id="h19" type="human" route="main" depart="0" departLane="0" departPos="770" departSpeed="25"/>
    <vehicle id="h20" type="human" route="main" depart="0" departLane="1" departPos="740" departSpeed="25"/>
    <vehicle id="h21" type="human" route="main" depart="0" departLane="0" departPos="690" departSpeed="25"/>
    <vehicle id="h22" type="human" route="main" depart="0" departLane="1" departPos="660" departSpeed="25"/>
    <vehicle id="h23" type="human" route="main" depart="0" departLane="0" departPos="610" departSpeed="25"/>
    <vehicle id="h24" type="human" route="main" depart="0" departLane="1" departPos="580" departSpeed="25"/>
    <vehicle id="h25" type="human" route="main" depart="0" departLane="0" departPos="530" departSpeed="25"/>
    <vehicle id="h26" type="human" route="main" depart="0" departLane="1" departPos="500" departSpeed="25"/>
    <vehicle id="h27" type="human" route="main" depart="0" departLane="0" departPos="450" departSpeed="25"/>
    <vehicle id="h28" type="human" route="main" depart="0" departLane="1" departPos="420" departSpeed="25"/>
    <vehicle id="h29" type="human" route="main" depart="0" departLane="0" departPos="370" departSpeed="25"/>
    <vehicle id="h30" type="human" route="main" depart="0" departLane="1" departPos="340" departSpeed="25"/>
    <vehicle id="h31" type="human" route="main" depart="0" departLane="0" departPos="290" departSpeed="25"/>
    <vehicle id="h32" type="human" route="main" depart="0" departLane="1" departPos="260" departSpeed="25"/>
    <vehicle id="h33" type="human" route="main" depart="0" departLane="0" departPos="210" departSpeed="25"/>
    <vehicle id="h34" type="human" route="main" depart="0" departLane="1" departPos="180" departSpeed="25"/>
    <vehicle id="h35" type="human" route="main" depart="0" departLane="0" departPos="130" departSpeed="25"/>
    <vehicle id="h36" type="human" route="main" depart="0" departLane="1" departPos="100" departSpeed="25"/>
    <vehicle id="h37" type="human" route="main" depart="0" departLane="0" departPos="50" departSpeed="25"/>
    <vehicle id="h38" type="human" route="main" depart="0" departLane="1" departPos="20" departSpeed="25"/>
    <flow id="hf" type="human" route="main" begin="0" end="600" vehsPerHour="900" departLane="best" departSpeed="desired"/>
    <flow id="rf1" type="human" route="ramp1" begin="5" end="65" period="exp(0.333333)" departLane="0" departSpeed="desired"/>
    <flow id="rf2" type="human" route="ramp2" begin="45" end="105" period="exp(0.333333)" departLane="0" departSpeed="desired"/>
    <flow id="rf3" type="human" route="ramp3" begin="85" end="145" period="exp(0.333333)" departLane="0" departSpeed="desired"/>
    <flow id="rf4" type="human" route="ramp4" begin="125" end="185" period="exp(0.333333)" departLane="0" departSpeed="desired"/>
    <flow id="rf5" type="human" route="ramp5" begin="165" end="225" period="exp(0.333333)" departLane="0" departSpeed="desired"/>
    <flow id="rf6" type="human" route="ramp6" begin="205" end="265" period="exp(0.333333)" departLane="0" departSpeed="desired"/>
    <flow id="rf7" type="human" route="ramp7" begin="245" end="305" period="exp(0.333333)" departLane="0" departSpeed="desired"/>
    <flow id="rf8" type="human" route="ramp8" begin="285" end="345" period="exp(0.333333)" departLane="0" departSpeed="desired"/>
    <flow id="rf9" type="human" route="ramp9" begin="325" end="385" period="exp(0.333333)" departLane="0" departSpeed="desired"/>
    <flow id="rf10" type="human" route="ramp10" begin="365" end="425" period="exp(0.333333)" departLane="0" departSpeed="desired"/>
    <flow id="rf11" type="human" route="ramp11" begin="405" end="465" period="exp(0.333333)" departLane="0" departSpeed="desired"/>
    <flow id="rf12" type="human" route="ramp12" begin="445" end="505" period="exp(0.333333)" departLane="0" departSpeed="desired"/>
    <flow id="rf13" type="human" route="ramp13" begin="485" end="545" period="exp(0.333333)" departLane="0" departSpeed="desired"/>
    <flow id="rf14" type="human" route="ramp14" begin="525" end="585" period="exp(0.333333)" departLane="0" departSpeed="desired"/>
    <flow id="rf15" type="human" route="ramp15" begin="565" end="600" period="exp(0.333333)" departLane="0" departSpeed="desired"/>
</routes>
