<?xml version="1.0" encoding="UTF-8"?>
<!-- A two-lane motorway with an on-ramp every 1.5 km (docs/traffic.md "Mixed traffic"): m0 (1.8 km)
     from n0, then eleven times a merge zone z<k> (300 m, from node a<k> to b<k>) and a main edge
     m<k> (1.2 km, to a<k+1>); the ramp ramp<k> (1 lane, 300 m) comes in from r<k>, 100 m south of
     the road, to a<k>. 18.3 km in all: the route file's platoon drives 15 km in its 10 minutes.
     Rebuild onramps.net.xml with: netconvert -c networks/onramps.netccfg -->
<nodes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/nodes_file.xsd">
    <node id="n0" x="0.0" y="0.0" type="priority"/>
    <node id="a1" x="1800.0" y="0.0" type="priority"/>
    <node id="r1" x="1500.0" y="-100.0" type="priority"/>
    <node id="b1" x="2100.0" y="0.0" type="priority"/>
    <node id="a2" x="3300.0" y="0.0" type="priority"/>
    <node id="r2" x="3000.0" y="-100.0" type="priority"/>
    <node id="b2" x="3600.0" y="0.0" type="priority"/>
    <node id="a3" x="4800.0" y="0.0" type="priority"/>
    <node id="r3" x="4500.0" y="-100.0" type="priority"/>
    <node id="b3" x="5100.0" y="0.0" type="priority"/>
    <node id="a4" x="6300.0" y="0.0" type="priority"/>
    <node id="r4" x="6000.0" y="-100.0" type="priority"/>
    <node id="b4" x="6600.0" y="0.0" type="priority"/>
    <node id="a5" x="7800.0" y="0.0" type="priority"/>
    <node id="r5" x="7500.0" y="-100.0" type="priority"/>
    <node id="b5" x="8100.0" y="0.0" type="priority"/>
    <node id="a6" x="9300.0" y="0.0" type="priority"/>
    <node id="r6" x="9000.0" y="-100.0" type="priority"/>
    <node id="b6" x="9600.0" y="0.0" type="priority"/>
    <node id="a7" x="10800.0" y="0.0" type="priority"/>
    <node id="r7" x="10500.0" y="-100.0" type="priority"/>
    <node id="b7" x="11100.0" y="0.0" type="priority"/>
    <node id="a8" x="12300.0" y="0.0" type="priority"/>
    <node id="r8" x="12000.0" y="-100.0" type="priority"/>
    <node id="b8" x="12600.0" y="0.0" type="priority"/>
    <node id="a9" x="13800.0" y="0.0" type="priority"/>
    <node id="r9" x="13500.0" y="-100.0" type="priority"/>
    <node id="b9" x="14100.0" y="0.0" type="priority"/>
    <node id="a10" x="15300.0" y="0.0" type="priority"/>
    <node id="r10" x="15000.0" y="-100.0" type="priority"/>
    <node id="b10" x="15600.0" y="0.0" type="priority"/>
    <node id="a11" x="16800.0" y="0.0" type="priority"/>
    <node id="r11" x="16500.0" y="-100.0" type="priority"/>
    <node id="b11" x="17100.0" y="0.0" type="priority"/>
    <node id="a12" x="18300.0" y="0.0" type="priority"/>
</nodes>
