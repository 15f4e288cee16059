<?xml version="1.0" encoding="UTF-8"?>
<!-- A two-lane motorway with an on-ramp every 1 km (docs/traffic.md "Mixed traffic"): m0 (2.3 km)
     from n0, then sixteen times a merge zone z<k> (300 m, from node a<k> to b<k>) and a main edge
     m<k> (700 m, to a<k+1>); the ramp ramp<k> (1 lane, 300 m) comes in from r<k>, 100 m south of
     the road, to a<k>. 18.3 km in all: the route file's platoon drives 15 km in its 10 minutes.
     Rebuild onramps.net.xml with: netconvert -c networks/onramps.netccfg -->
<nodes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/nodes_file.xsd">
    <node id="n0" x="0.0" y="0.0" type="priority"/>
    <node id="a1" x="2300.0" y="0.0" type="priority"/>
    <node id="r1" x="2000.0" y="-100.0" type="priority"/>
    <node id="b1" x="2600.0" y="0.0" type="priority"/>
    <node id="a2" x="3300.0" y="0.0" type="priority"/>
    <node id="r2" x="3000.0" y="-100.0" type="priority"/>
    <node id="b2" x="3600.0" y="0.0" type="priority"/>
    <node id="a3" x="4300.0" y="0.0" type="priority"/>
    <node id="r3" x="4000.0" y="-100.0" type="priority"/>
    <node id="b3" x="4600.0" y="0.0" type="priority"/>
    <node id="a4" x="5300.0" y="0.0" type="priority"/>
    <node id="r4" x="5000.0" y="-100.0" type="priority"/>
    <node id="b4" x="5600.0" y="0.0" type="priority"/>
    <node id="a5" x="6300.0" y="0.0" type="priority"/>
    <node id="r5" x="6000.0" y="-100.0" type="priority"/>
    <node id="b5" x="6600.0" y="0.0" type="priority"/>
    <node id="a6" x="7300.0" y="0.0" type="priority"/>
    <node id="r6" x="7000.0" y="-100.0" type="priority"/>
    <node id="b6" x="7600.0" y="0.0" type="priority"/>
    <node id="a7" x="8300.0" y="0.0" type="priority"/>
    <node id="r7" x="8000.0" y="-100.0" type="priority"/>
    <node id="b7" x="8600.0" y="0.0" type="priority"/>
    <node id="a8" x="9300.0" y="0.0" type="priority"/>
    <node id="r8" x="9000.0" y="-100.0" type="priority"/>
    <node id="b8" x="9600.0" y="0.0" type="priority"/>
    <node id="a9" x="10300.0" y="0.0" type="priority"/>
    <node id="r9" x="10000.0" y="-100.0" type="priority"/>
    <node id="b9" x="10600.0" y="0.0" type="priority"/>
    <node id="a10" x="11300.0" y="0.0" type="priority"/>
    <node id="r10" x="11000.0" y="-100.0" type="priority"/>
    <node id="b10" x="11600.0" y="0.0" type="priority"/>
    <node id="a11" x="12300.0" y="0.0" type="priority"/>
    <node id="r11" x="12000.0" y="-100.0" type="priority"/>
    <node id="b11" x="12600.0" y="0.0" type="priority"/>
    <node id="a12" x="13300.0" y="0.0" type="priority"/>
    <node id="r12" x="13000.0" y="-100.0" type="priority"/>
    <node id="b12" x="13600.0" y="0.0" type="priority"/>
    <node id="a13" x="14300.0" y="0.0" type="priority"/>
    <node id="r13" x="14000.0" y="-100.0" type="priority"/>
    <node id="b13" x="14600.0" y="0.0" type="priority"/>
    <node id="a14" x="15300.0" y="0.0" type="priority"/>
    <node id="r14" x="15000.0" y="-100.0" type="priority"/>
    <node id="b14" x="15600.0" y="0.0" type="priority"/>
    <node id="a15" x="16300.0" y="0.0" type="priority"/>
    <node id="r15" x="16000.0" y="-100.0" type="priority"/>
    <node id="b15" x="16600.0" y="0.0" type="priority"/>
    <node id="a16" x="17300.0" y="0.0" type="priority"/>
    <node id="r16" x="17000.0" y="-100.0" type="priority"/>
    <node id="b16" x="17600.0" y="0.0" type="priority"/>
    <node id="a17" x="18300.0" y="0.0" type="priority"/>
</nodes>
