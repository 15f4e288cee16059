<?xml version="1.0" encoding="UTF-8"?>
<!-- Edges (lane 0 = right): m<k> the motorway, 2 lanes at 33.33 m/s; z<k> its merge zones, 3 lanes,
     lane 0 the acceleration lane that ends (onramps.con.xml gives it no successor); ramp<k> the
     ramps, 1 lane at 25 m/s (the platoon's speed, so ramp cars reach the merge at its pace). -->
<edges xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/edges_file.xsd">
    <edge id="m0" from="n0" to="a1" priority="3" numLanes="2" speed="33.33"/>
    <edge id="ramp1" from="r1" to="a1" priority="1" numLanes="1" speed="25.0"/>
    <edge id="z1" from="a1" to="b1" priority="3" numLanes="3" speed="33.33"/>
    <edge id="m1" from="b1" to="a2" priority="3" numLanes="2" speed="33.33"/>
    <edge id="ramp2" from="r2" to="a2" priority="1" numLanes="1" speed="25.0"/>
    <edge id="z2" from="a2" to="b2" priority="3" numLanes="3" speed="33.33"/>
    <edge id="m2" from="b2" to="a3" priority="3" numLanes="2" speed="33.33"/>
    <edge id="ramp3" from="r3" to="a3" priority="1" numLanes="1" speed="25.0"/>
    <edge id="z3" from="a3" to="b3" priority="3" numLanes="3" speed="33.33"/>
    <edge id="m3" from="b3" to="a4" priority="3" numLanes="2" speed="33.33"/>
    <edge id="ramp4" from="r4" to="a4" priority="1" numLanes="1" speed="25.0"/>
    <edge id="z4" from="a4" to="b4" priority="3" numLanes="3" speed="33.33"/>
    <edge id="m4" from="b4" to="a5" priority="3" numLanes="2" speed="33.33"/>
    <edge id="ramp5" from="r5" to="a5" priority="1" numLanes="1" speed="25.0"/>
    <edge id="z5" from="a5" to="b5" priority="3" numLanes="3" speed="33.33"/>
    <edge id="m5" from="b5" to="a6" priority="3" numLanes="2" speed="33.33"/>
    <edge id="ramp6" from="r6" to="a6" priority="1" numLanes="1" speed="25.0"/>
    <edge id="z6" from="a6" to="b6" priority="3" numLanes="3" speed="33.33"/>
    <edge id="m6" from="b6" to="a7" priority="3" numLanes="2" speed="33.33"/>
    <edge id="ramp7" from="r7" to="a7" priority="1" numLanes="1" speed="25.0"/>
    <edge id="z7" from="a7" to="b7" priority="3" numLanes="3" speed="33.33"/>
    <edge id="m7" from="b7" to="a8" priority="3" numLanes="2" speed="33.33"/>
    <edge id="ramp8" from="r8" to="a8" priority="1" numLanes="1" speed="25.0"/>
    <edge id="z8" from="a8" to="b8" priority="3" numLanes="3" speed="33.33"/>
    <edge id="m8" from="b8" to="a9" priority="3" numLanes="2" speed="33.33"/>
    <edge id="ramp9" from="r9" to="a9" priority="1" numLanes="1" speed="25.0"/>
    <edge id="z9" from="a9" to="b9" priority="3" numLanes="3" speed="33.33"/>
    <edge id="m9" from="b9" to="a10" priority="3" numLanes="2" speed="33.33"/>
    <edge id="ramp10" from="r10" to="a10" priority="1" numLanes="1" speed="25.0"/>
    <edge id="z10" from="a10" to="b10" priority="3" numLanes="3" speed="33.33"/>
    <edge id="m10" from="b10" to="a11" priority="3" numLanes="2" speed="33.33"/>
    <edge id="ramp11" from="r11" to="a11" priority="1" numLanes="1" speed="25.0"/>
    <edge id="z11" from="a11" to="b11" priority="3" numLanes="3" speed="33.33"/>
    <edge id="m11" from="b11" to="a12" priority="3" numLanes="2" speed="33.33"/>
    <edge id="ramp12" from="r12" to="a12" priority="1" numLanes="1" speed="25.0"/>
    <edge id="z12" from="a12" to="b12" priority="3" numLanes="3" speed="33.33"/>
    <edge id="m12" from="b12" to="a13" priority="3" numLanes="2" speed="33.33"/>
    <edge id="ramp13" from="r13" to="a13" priority="1" numLanes="1" speed="25.0"/>
    <edge id="z13" from="a13" to="b13" priority="3" numLanes="3" speed="33.33"/>
    <edge id="m13" from="b13" to="a14" priority="3" numLanes="2" speed="33.33"/>
    <edge id="ramp14" from="r14" to="a14" priority="1" numLanes="1" speed="25.0"/>
    <edge id="z14" from="a14" to="b14" priority="3" numLanes="3" speed="33.33"/>
    <edge id="m14" from="b14" to="a15" priority="3" numLanes="2" speed="33.33"/>
    <edge id="ramp15" from="r15" to="a15" priority="1" numLanes="1" speed="25.0"/>
    <edge id="z15" from="a15" to="b15" priority="3" numLanes="3" speed="33.33"/>
    <edge id="m15" from="b15" to="a16" priority="3" numLanes="2" speed="33.33"/>
    <edge id="ramp16" from="r16" to="a16" priority="1" numLanes="1" speed="25.0"/>
    <edge id="z16" from="a16" to="b16" priority="3" numLanes="3" speed="33.33"/>
    <edge id="m16" from="b16" to="a17" priority="3" numLanes="2" speed="33.33"/>
</edges>
