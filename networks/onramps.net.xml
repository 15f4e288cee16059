<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-18T10:51:09.020217+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="networks/onramps.nod.xml"/>
        <edge-files value="networks/onramps.edg.xml"/>
        <connection-files value="networks/onramps.con.xml"/>
    </input>

    <output>
        <output-file value="networks/onramps.net.xml"/>
    </output>

    <junctions>
        <no-turnarounds value="true"/>
    </junctions>

    <report>
        <no-warnings value="true"/>
    </report>

</netconvertConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,100.00" convBoundary="0.00,0.00,18300.00,100.00" origBoundary="0.00,-100.00,18300.00,0.00" projParameter="!"/>

    <edge id=":a1_0" function="internal">
        <lane id=":a1_0_0" index="0" speed="18.05" length="3.50" shape="2279.39,91.44 2280.38,91.76 2281.07,91.93 2281.78,91.99 2282.82,92.00"/>
    </edge>
    <edge id=":a1_1" function="internal">
        <lane id=":a1_1_0" index="0" speed="33.33" length="3.52" shape="2279.30,95.20 2282.82,95.20"/>
        <lane id=":a1_1_1" index="1" speed="33.33" length="3.52" shape="2279.30,98.40 2282.82,98.40"/>
    </edge>
    <edge id=":a10_0" function="internal">
        <lane id=":a10_0_0" index="0" speed="18.05" length="3.50" shape="11279.39,91.44 11280.38,91.76 11281.07,91.93 11281.78,91.99 11282.82,92.00"/>
    </edge>
    <edge id=":a10_1" function="internal">
        <lane id=":a10_1_0" index="0" speed="33.33" length="3.52" shape="11279.30,95.20 11282.82,95.20"/>
        <lane id=":a10_1_1" index="1" speed="33.33" length="3.52" shape="11279.30,98.40 11282.82,98.40"/>
    </edge>
    <edge id=":a11_0" function="internal">
        <lane id=":a11_0_0" index="0" speed="18.05" length="3.50" shape="12279.39,91.44 12280.38,91.76 12281.07,91.93 12281.78,91.99 12282.82,92.00"/>
    </edge>
    <edge id=":a11_1" function="internal">
        <lane id=":a11_1_0" index="0" speed="33.33" length="3.52" shape="12279.30,95.20 12282.82,95.20"/>
        <lane id=":a11_1_1" index="1" speed="33.33" length="3.52" shape="12279.30,98.40 12282.82,98.40"/>
    </edge>
    <edge id=":a12_0" function="internal">
        <lane id=":a12_0_0" index="0" speed="18.05" length="3.50" shape="13279.39,91.44 13280.38,91.76 13281.07,91.93 13281.78,91.99 13282.82,92.00"/>
    </edge>
    <edge id=":a12_1" function="internal">
        <lane id=":a12_1_0" index="0" speed="33.33" length="3.52" shape="13279.30,95.20 13282.82,95.20"/>
        <lane id=":a12_1_1" index="1" speed="33.33" length="3.52" shape="13279.30,98.40 13282.82,98.40"/>
    </edge>
    <edge id=":a13_0" function="internal">
        <lane id=":a13_0_0" index="0" speed="18.05" length="3.50" shape="14279.39,91.44 14280.38,91.76 14281.07,91.93 14281.78,91.99 14282.82,92.00"/>
    </edge>
    <edge id=":a13_1" function="internal">
        <lane id=":a13_1_0" index="0" speed="33.33" length="3.52" shape="14279.30,95.20 14282.82,95.20"/>
        <lane id=":a13_1_1" index="1" speed="33.33" length="3.52" shape="14279.30,98.40 14282.82,98.40"/>
    </edge>
    <edge id=":a14_0" function="internal">
        <lane id=":a14_0_0" index="0" speed="18.05" length="3.50" shape="15279.39,91.44 15280.38,91.76 15281.07,91.93 15281.78,91.99 15282.82,92.00"/>
    </edge>
    <edge id=":a14_1" function="internal">
        <lane id=":a14_1_0" index="0" speed="33.33" length="3.52" shape="15279.30,95.20 15282.82,95.20"/>
        <lane id=":a14_1_1" index="1" speed="33.33" length="3.52" shape="15279.30,98.40 15282.82,98.40"/>
    </edge>
    <edge id=":a15_0" function="internal">
        <lane id=":a15_0_0" index="0" speed="18.05" length="3.50" shape="16279.39,91.44 16280.38,91.76 16281.07,91.93 16281.78,91.99 16282.82,92.00"/>
    </edge>
    <edge id=":a15_1" function="internal">
        <lane id=":a15_1_0" index="0" speed="33.33" length="3.52" shape="16279.30,95.20 16282.82,95.20"/>
        <lane id=":a15_1_1" index="1" speed="33.33" length="3.52" shape="16279.30,98.40 16282.82,98.40"/>
    </edge>
    <edge id=":a16_0" function="internal">
        <lane id=":a16_0_0" index="0" speed="18.05" length="3.50" shape="17279.39,91.44 17280.38,91.76 17281.07,91.93 17281.78,91.99 17282.82,92.00"/>
    </edge>
    <edge id=":a16_1" function="internal">
        <lane id=":a16_1_0" index="0" speed="33.33" length="3.52" shape="17279.30,95.20 17282.82,95.20"/>
        <lane id=":a16_1_1" index="1" speed="33.33" length="3.52" shape="17279.30,98.40 17282.82,98.40"/>
    </edge>
    <edge id=":a2_0" function="internal">
        <lane id=":a2_0_0" index="0" speed="18.05" length="3.50" shape="3279.39,91.44 3280.38,91.76 3281.07,91.93 3281.78,91.99 3282.82,92.00"/>
    </edge>
    <edge id=":a2_1" function="internal">
        <lane id=":a2_1_0" index="0" speed="33.33" length="3.52" shape="3279.30,95.20 3282.82,95.20"/>
        <lane id=":a2_1_1" index="1" speed="33.33" length="3.52" shape="3279.30,98.40 3282.82,98.40"/>
    </edge>
    <edge id=":a3_0" function="internal">
        <lane id=":a3_0_0" index="0" speed="18.05" length="3.50" shape="4279.39,91.44 4280.38,91.76 4281.07,91.93 4281.78,91.99 4282.82,92.00"/>
    </edge>
    <edge id=":a3_1" function="internal">
        <lane id=":a3_1_0" index="0" speed="33.33" length="3.52" shape="4279.30,95.20 4282.82,95.20"/>
        <lane id=":a3_1_1" index="1" speed="33.33" length="3.52" shape="4279.30,98.40 4282.82,98.40"/>
    </edge>
    <edge id=":a4_0" function="internal">
        <lane id=":a4_0_0" index="0" speed="18.05" length="3.50" shape="5279.39,91.44 5280.38,91.76 5281.07,91.93 5281.78,91.99 5282.82,92.00"/>
    </edge>
    <edge id=":a4_1" function="internal">
        <lane id=":a4_1_0" index="0" speed="33.33" length="3.52" shape="5279.30,95.20 5282.82,95.20"/>
        <lane id=":a4_1_1" index="1" speed="33.33" length="3.52" shape="5279.30,98.40 5282.82,98.40"/>
    </edge>
    <edge id=":a5_0" function="internal">
        <lane id=":a5_0_0" index="0" speed="18.05" length="3.50" shape="6279.39,91.44 6280.38,91.76 6281.07,91.93 6281.78,91.99 6282.82,92.00"/>
    </edge>
    <edge id=":a5_1" function="internal">
        <lane id=":a5_1_0" index="0" speed="33.33" length="3.52" shape="6279.30,95.20 6282.82,95.20"/>
        <lane id=":a5_1_1" index="1" speed="33.33" length="3.52" shape="6279.30,98.40 6282.82,98.40"/>
    </edge>
    <edge id=":a6_0" function="internal">
        <lane id=":a6_0_0" index="0" speed="18.05" length="3.50" shape="7279.39,91.44 7280.38,91.76 7281.07,91.93 7281.78,91.99 7282.82,92.00"/>
    </edge>
    <edge id=":a6_1" function="internal">
        <lane id=":a6_1_0" index="0" speed="33.33" length="3.52" shape="7279.30,95.20 7282.82,95.20"/>
        <lane id=":a6_1_1" index="1" speed="33.33" length="3.52" shape="7279.30,98.40 7282.82,98.40"/>
    </edge>
    <edge id=":a7_0" function="internal">
        <lane id=":a7_0_0" index="0" speed="18.05" length="3.50" shape="8279.39,91.44 8280.38,91.76 8281.07,91.93 8281.78,91.99 8282.82,92.00"/>
    </edge>
    <edge id=":a7_1" function="internal">
        <lane id=":a7_1_0" index="0" speed="33.33" length="3.52" shape="8279.30,95.20 8282.82,95.20"/>
        <lane id=":a7_1_1" index="1" speed="33.33" length="3.52" shape="8279.30,98.40 8282.82,98.40"/>
    </edge>
    <edge id=":a8_0" function="internal">
        <lane id=":a8_0_0" index="0" speed="18.05" length="3.50" shape="9279.39,91.44 9280.38,91.76 9281.07,91.93 9281.78,91.99 9282.82,92.00"/>
    </edge>
    <edge id=":a8_1" function="internal">
        <lane id=":a8_1_0" index="0" speed="33.33" length="3.52" shape="9279.30,95.20 9282.82,95.20"/>
        <lane id=":a8_1_1" index="1" speed="33.33" length="3.52" shape="9279.30,98.40 9282.82,98.40"/>
    </edge>
    <edge id=":a9_0" function="internal">
        <lane id=":a9_0_0" index="0" speed="18.05" length="3.50" shape="10279.39,91.44 10280.38,91.76 10281.07,91.93 10281.78,91.99 10282.82,92.00"/>
    </edge>
    <edge id=":a9_1" function="internal">
        <lane id=":a9_1_0" index="0" speed="33.33" length="3.52" shape="10279.30,95.20 10282.82,95.20"/>
        <lane id=":a9_1_1" index="1" speed="33.33" length="3.52" shape="10279.30,98.40 10282.82,98.40"/>
    </edge>
    <edge id=":b1_0" function="internal">
        <lane id=":b1_0_0" index="0" speed="33.33" length="8.00" shape="2596.00,95.20 2604.00,95.20"/>
        <lane id=":b1_0_1" index="1" speed="33.33" length="8.00" shape="2596.00,98.40 2604.00,98.40"/>
    </edge>
    <edge id=":b10_0" function="internal">
        <lane id=":b10_0_0" index="0" speed="33.33" length="8.00" shape="11596.00,95.20 11604.00,95.20"/>
        <lane id=":b10_0_1" index="1" speed="33.33" length="8.00" shape="11596.00,98.40 11604.00,98.40"/>
    </edge>
    <edge id=":b11_0" function="internal">
        <lane id=":b11_0_0" index="0" speed="33.33" length="8.00" shape="12596.00,95.20 12604.00,95.20"/>
        <lane id=":b11_0_1" index="1" speed="33.33" length="8.00" shape="12596.00,98.40 12604.00,98.40"/>
    </edge>
    <edge id=":b12_0" function="internal">
        <lane id=":b12_0_0" index="0" speed="33.33" length="8.00" shape="13596.00,95.20 13604.00,95.20"/>
        <lane id=":b12_0_1" index="1" speed="33.33" length="8.00" shape="13596.00,98.40 13604.00,98.40"/>
    </edge>
    <edge id=":b13_0" function="internal">
        <lane id=":b13_0_0" index="0" speed="33.33" length="8.00" shape="14596.00,95.20 14604.00,95.20"/>
        <lane id=":b13_0_1" index="1" speed="33.33" length="8.00" shape="14596.00,98.40 14604.00,98.40"/>
    </edge>
    <edge id=":b14_0" function="internal">
        <lane id=":b14_0_0" index="0" speed="33.33" length="8.00" shape="15596.00,95.20 15604.00,95.20"/>
        <lane id=":b14_0_1" index="1" speed="33.33" length="8.00" shape="15596.00,98.40 15604.00,98.40"/>
    </edge>
    <edge id=":b15_0" function="internal">
        <lane id=":b15_0_0" index="0" speed="33.33" length="8.00" shape="16596.00,95.20 16604.00,95.20"/>
        <lane id=":b15_0_1" index="1" speed="33.33" length="8.00" shape="16596.00,98.40 16604.00,98.40"/>
    </edge>
    <edge id=":b16_0" function="internal">
        <lane id=":b16_0_0" index="0" speed="33.33" length="8.00" shape="17596.00,95.20 17604.00,95.20"/>
        <lane id=":b16_0_1" index="1" speed="33.33" length="8.00" shape="17596.00,98.40 17604.00,98.40"/>
    </edge>
    <edge id=":b2_0" function="internal">
        <lane id=":b2_0_0" index="0" speed="33.33" length="8.00" shape="3596.00,95.20 3604.00,95.20"/>
        <lane id=":b2_0_1" index="1" speed="33.33" length="8.00" shape="3596.00,98.40 3604.00,98.40"/>
    </edge>
    <edge id=":b3_0" function="internal">
        <lane id=":b3_0_0" index="0" speed="33.33" length="8.00" shape="4596.00,95.20 4604.00,95.20"/>
        <lane id=":b3_0_1" index="1" speed="33.33" length="8.00" shape="4596.00,98.40 4604.00,98.40"/>
    </edge>
    <edge id=":b4_0" function="internal">
        <lane id=":b4_0_0" index="0" speed="33.33" length="8.00" shape="5596.00,95.20 5604.00,95.20"/>
        <lane id=":b4_0_1" index="1" speed="33.33" length="8.00" shape="5596.00,98.40 5604.00,98.40"/>
    </edge>
    <edge id=":b5_0" function="internal">
        <lane id=":b5_0_0" index="0" speed="33.33" length="8.00" shape="6596.00,95.20 6604.00,95.20"/>
        <lane id=":b5_0_1" index="1" speed="33.33" length="8.00" shape="6596.00,98.40 6604.00,98.40"/>
    </edge>
    <edge id=":b6_0" function="internal">
        <lane id=":b6_0_0" index="0" speed="33.33" length="8.00" shape="7596.00,95.20 7604.00,95.20"/>
        <lane id=":b6_0_1" index="1" speed="33.33" length="8.00" shape="7596.00,98.40 7604.00,98.40"/>
    </edge>
    <edge id=":b7_0" function="internal">
        <lane id=":b7_0_0" index="0" speed="33.33" length="8.00" shape="8596.00,95.20 8604.00,95.20"/>
        <lane id=":b7_0_1" index="1" speed="33.33" length="8.00" shape="8596.00,98.40 8604.00,98.40"/>
    </edge>
    <edge id=":b8_0" function="internal">
        <lane id=":b8_0_0" index="0" speed="33.33" length="8.00" shape="9596.00,95.20 9604.00,95.20"/>
        <lane id=":b8_0_1" index="1" speed="33.33" length="8.00" shape="9596.00,98.40 9604.00,98.40"/>
    </edge>
    <edge id=":b9_0" function="internal">
        <lane id=":b9_0_0" index="0" speed="33.33" length="8.00" shape="10596.00,95.20 10604.00,95.20"/>
        <lane id=":b9_0_1" index="1" speed="33.33" length="8.00" shape="10596.00,98.40 10604.00,98.40"/>
    </edge>

    <edge id="m0" from="n0" to="a1" priority="3">
        <lane id="m0_0" index="0" speed="33.33" length="2279.30" shape="0.00,95.20 2279.30,95.20"/>
        <lane id="m0_1" index="1" speed="33.33" length="2279.30" shape="0.00,98.40 2279.30,98.40"/>
    </edge>
    <edge id="m1" from="b1" to="a2" priority="3">
        <lane id="m1_0" index="0" speed="33.33" length="675.30" shape="2604.00,95.20 3279.30,95.20"/>
        <lane id="m1_1" index="1" speed="33.33" length="675.30" shape="2604.00,98.40 3279.30,98.40"/>
    </edge>
    <edge id="m10" from="b10" to="a11" priority="3">
        <lane id="m10_0" index="0" speed="33.33" length="675.30" shape="11604.00,95.20 12279.30,95.20"/>
        <lane id="m10_1" index="1" speed="33.33" length="675.30" shape="11604.00,98.40 12279.30,98.40"/>
    </edge>
    <edge id="m11" from="b11" to="a12" priority="3">
        <lane id="m11_0" index="0" speed="33.33" length="675.30" shape="12604.00,95.20 13279.30,95.20"/>
        <lane id="m11_1" index="1" speed="33.33" length="675.30" shape="12604.00,98.40 13279.30,98.40"/>
    </edge>
    <edge id="m12" from="b12" to="a13" priority="3">
        <lane id="m12_0" index="0" speed="33.33" length="675.30" shape="13604.00,95.20 14279.30,95.20"/>
        <lane id="m12_1" index="1" speed="33.33" length="675.30" shape="13604.00,98.40 14279.30,98.40"/>
    </edge>
    <edge id="m13" from="b13" to="a14" priority="3">
        <lane id="m13_0" index="0" speed="33.33" length="675.30" shape="14604.00,95.20 15279.30,95.20"/>
        <lane id="m13_1" index="1" speed="33.33" length="675.30" shape="14604.00,98.40 15279.30,98.40"/>
    </edge>
    <edge id="m14" from="b14" to="a15" priority="3">
        <lane id="m14_0" index="0" speed="33.33" length="675.30" shape="15604.00,95.20 16279.30,95.20"/>
        <lane id="m14_1" index="1" speed="33.33" length="675.30" shape="15604.00,98.40 16279.30,98.40"/>
    </edge>
    <edge id="m15" from="b15" to="a16" priority="3">
        <lane id="m15_0" index="0" speed="33.33" length="675.30" shape="16604.00,95.20 17279.30,95.20"/>
        <lane id="m15_1" index="1" speed="33.33" length="675.30" shape="16604.00,98.40 17279.30,98.40"/>
    </edge>
    <edge id="m16" from="b16" to="a17" priority="3">
        <lane id="m16_0" index="0" speed="33.33" length="696.00" shape="17604.00,95.20 18300.00,95.20"/>
        <lane id="m16_1" index="1" speed="33.33" length="696.00" shape="17604.00,98.40 18300.00,98.40"/>
    </edge>
    <edge id="m2" from="b2" to="a3" priority="3">
        <lane id="m2_0" index="0" speed="33.33" length="675.30" shape="3604.00,95.20 4279.30,95.20"/>
        <lane id="m2_1" index="1" speed="33.33" length="675.30" shape="3604.00,98.40 4279.30,98.40"/>
    </edge>
    <edge id="m3" from="b3" to="a4" priority="3">
        <lane id="m3_0" index="0" speed="33.33" length="675.30" shape="4604.00,95.20 5279.30,95.20"/>
        <lane id="m3_1" index="1" speed="33.33" length="675.30" shape="4604.00,98.40 5279.30,98.40"/>
    </edge>
    <edge id="m4" from="b4" to="a5" priority="3">
        <lane id="m4_0" index="0" speed="33.33" length="675.30" shape="5604.00,95.20 6279.30,95.20"/>
        <lane id="m4_1" index="1" speed="33.33" length="675.30" shape="5604.00,98.40 6279.30,98.40"/>
    </edge>
    <edge id="m5" from="b5" to="a6" priority="3">
        <lane id="m5_0" index="0" speed="33.33" length="675.30" shape="6604.00,95.20 7279.30,95.20"/>
        <lane id="m5_1" index="1" speed="33.33" length="675.30" shape="6604.00,98.40 7279.30,98.40"/>
    </edge>
    <edge id="m6" from="b6" to="a7" priority="3">
        <lane id="m6_0" index="0" speed="33.33" length="675.30" shape="7604.00,95.20 8279.30,95.20"/>
        <lane id="m6_1" index="1" speed="33.33" length="675.30" shape="7604.00,98.40 8279.30,98.40"/>
    </edge>
    <edge id="m7" from="b7" to="a8" priority="3">
        <lane id="m7_0" index="0" speed="33.33" length="675.30" shape="8604.00,95.20 9279.30,95.20"/>
        <lane id="m7_1" index="1" speed="33.33" length="675.30" shape="8604.00,98.40 9279.30,98.40"/>
    </edge>
    <edge id="m8" from="b8" to="a9" priority="3">
        <lane id="m8_0" index="0" speed="33.33" length="675.30" shape="9604.00,95.20 10279.30,95.20"/>
        <lane id="m8_1" index="1" speed="33.33" length="675.30" shape="9604.00,98.40 10279.30,98.40"/>
    </edge>
    <edge id="m9" from="b9" to="a10" priority="3">
        <lane id="m9_0" index="0" speed="33.33" length="675.30" shape="10604.00,95.20 11279.30,95.20"/>
        <lane id="m9_1" index="1" speed="33.33" length="675.30" shape="10604.00,98.40 11279.30,98.40"/>
    </edge>
    <edge id="ramp1" from="r1" to="a1" priority="1">
        <lane id="ramp1_0" index="0" speed="25.00" length="293.97" shape="2000.51,-1.52 2279.39,91.44"/>
    </edge>
    <edge id="ramp10" from="r10" to="a10" priority="1">
        <lane id="ramp10_0" index="0" speed="25.00" length="293.97" shape="11000.51,-1.52 11279.39,91.44"/>
    </edge>
    <edge id="ramp11" from="r11" to="a11" priority="1">
        <lane id="ramp11_0" index="0" speed="25.00" length="293.97" shape="12000.51,-1.52 12279.39,91.44"/>
    </edge>
    <edge id="ramp12" from="r12" to="a12" priority="1">
        <lane id="ramp12_0" index="0" speed="25.00" length="293.97" shape="13000.51,-1.52 13279.39,91.44"/>
    </edge>
    <edge id="ramp13" from="r13" to="a13" priority="1">
        <lane id="ramp13_0" index="0" speed="25.00" length="293.97" shape="14000.51,-1.52 14279.39,91.44"/>
    </edge>
    <edge id="ramp14" from="r14" to="a14" priority="1">
        <lane id="ramp14_0" index="0" speed="25.00" length="293.97" shape="15000.51,-1.52 15279.39,91.44"/>
    </edge>
    <edge id="ramp15" from="r15" to="a15" priority="1">
        <lane id="ramp15_0" index="0" speed="25.00" length="293.97" shape="16000.51,-1.52 16279.39,91.44"/>
    </edge>
    <edge id="ramp16" from="r16" to="a16" priority="1">
        <lane id="ramp16_0" index="0" speed="25.00" length="293.97" shape="17000.51,-1.52 17279.39,91.44"/>
    </edge>
    <edge id="ramp2" from="r2" to="a2" priority="1">
        <lane id="ramp2_0" index="0" speed="25.00" length="293.97" shape="3000.51,-1.52 3279.39,91.44"/>
    </edge>
    <edge id="ramp3" from="r3" to="a3" priority="1">
        <lane id="ramp3_0" index="0" speed="25.00" length="293.97" shape="4000.51,-1.52 4279.39,91.44"/>
    </edge>
    <edge id="ramp4" from="r4" to="a4" priority="1">
        <lane id="ramp4_0" index="0" speed="25.00" length="293.97" shape="5000.51,-1.52 5279.39,91.44"/>
    </edge>
    <edge id="ramp5" from="r5" to="a5" priority="1">
        <lane id="ramp5_0" index="0" speed="25.00" length="293.97" shape="6000.51,-1.52 6279.39,91.44"/>
    </edge>
    <edge id="ramp6" from="r6" to="a6" priority="1">
        <lane id="ramp6_0" index="0" speed="25.00" length="293.97" shape="7000.51,-1.52 7279.39,91.44"/>
    </edge>
    <edge id="ramp7" from="r7" to="a7" priority="1">
        <lane id="ramp7_0" index="0" speed="25.00" length="293.97" shape="8000.51,-1.52 8279.39,91.44"/>
    </edge>
    <edge id="ramp8" from="r8" to="a8" priority="1">
        <lane id="ramp8_0" index="0" speed="25.00" length="293.97" shape="9000.51,-1.52 9279.39,91.44"/>
    </edge>
    <edge id="ramp9" from="r9" to="a9" priority="1">
        <lane id="ramp9_0" index="0" speed="25.00" length="293.97" shape="10000.51,-1.52 10279.39,91.44"/>
    </edge>
    <edge id="z1" from="a1" to="b1" priority="3">
        <lane id="z1_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="2282.82,92.00 2596.00,92.00"/>
        <lane id="z1_1" index="1" speed="33.33" length="313.18" shape="2282.82,95.20 2596.00,95.20"/>
        <lane id="z1_2" index="2" speed="33.33" length="313.18" shape="2282.82,98.40 2596.00,98.40"/>
    </edge>
    <edge id="z10" from="a10" to="b10" priority="3">
        <lane id="z10_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="11282.82,92.00 11596.00,92.00"/>
        <lane id="z10_1" index="1" speed="33.33" length="313.18" shape="11282.82,95.20 11596.00,95.20"/>
        <lane id="z10_2" index="2" speed="33.33" length="313.18" shape="11282.82,98.40 11596.00,98.40"/>
    </edge>
    <edge id="z11" from="a11" to="b11" priority="3">
        <lane id="z11_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="12282.82,92.00 12596.00,92.00"/>
        <lane id="z11_1" index="1" speed="33.33" length="313.18" shape="12282.82,95.20 12596.00,95.20"/>
        <lane id="z11_2" index="2" speed="33.33" length="313.18" shape="12282.82,98.40 12596.00,98.40"/>
    </edge>
    <edge id="z12" from="a12" to="b12" priority="3">
        <lane id="z12_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="13282.82,92.00 13596.00,92.00"/>
        <lane id="z12_1" index="1" speed="33.33" length="313.18" shape="13282.82,95.20 13596.00,95.20"/>
        <lane id="z12_2" index="2" speed="33.33" length="313.18" shape="13282.82,98.40 13596.00,98.40"/>
    </edge>
    <edge id="z13" from="a13" to="b13" priority="3">
        <lane id="z13_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="14282.82,92.00 14596.00,92.00"/>
        <lane id="z13_1" index="1" speed="33.33" length="313.18" shape="14282.82,95.20 14596.00,95.20"/>
        <lane id="z13_2" index="2" speed="33.33" length="313.18" shape="14282.82,98.40 14596.00,98.40"/>
    </edge>
    <edge id="z14" from="a14" to="b14" priority="3">
        <lane id="z14_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="15282.82,92.00 15596.00,92.00"/>
        <lane id="z14_1" index="1" speed="33.33" length="313.18" shape="15282.82,95.20 15596.00,95.20"/>
        <lane id="z14_2" index="2" speed="33.33" length="313.18" shape="15282.82,98.40 15596.00,98.40"/>
    </edge>
    <edge id="z15" from="a15" to="b15" priority="3">
        <lane id="z15_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="16282.82,92.00 16596.00,92.00"/>
        <lane id="z15_1" index="1" speed="33.33" length="313.18" shape="16282.82,95.20 16596.00,95.20"/>
        <lane id="z15_2" index="2" speed="33.33" length="313.18" shape="16282.82,98.40 16596.00,98.40"/>
    </edge>
    <edge id="z16" from="a16" to="b16" priority="3">
        <lane id="z16_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="17282.82,92.00 17596.00,92.00"/>
        <lane id="z16_1" index="1" speed="33.33" length="313.18" shape="17282.82,95.20 17596.00,95.20"/>
        <lane id="z16_2" index="2" speed="33.33" length="313.18" shape="17282.82,98.40 17596.00,98.40"/>
    </edge>
    <edge id="z2" from="a2" to="b2" priority="3">
        <lane id="z2_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="3282.82,92.00 3596.00,92.00"/>
        <lane id="z2_1" index="1" speed="33.33" length="313.18" shape="3282.82,95.20 3596.00,95.20"/>
        <lane id="z2_2" index="2" speed="33.33" length="313.18" shape="3282.82,98.40 3596.00,98.40"/>
    </edge>
    <edge id="z3" from="a3" to="b3" priority="3">
        <lane id="z3_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="4282.82,92.00 4596.00,92.00"/>
        <lane id="z3_1" index="1" speed="33.33" length="313.18" shape="4282.82,95.20 4596.00,95.20"/>
        <lane id="z3_2" index="2" speed="33.33" length="313.18" shape="4282.82,98.40 4596.00,98.40"/>
    </edge>
    <edge id="z4" from="a4" to="b4" priority="3">
        <lane id="z4_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="5282.82,92.00 5596.00,92.00"/>
        <lane id="z4_1" index="1" speed="33.33" length="313.18" shape="5282.82,95.20 5596.00,95.20"/>
        <lane id="z4_2" index="2" speed="33.33" length="313.18" shape="5282.82,98.40 5596.00,98.40"/>
    </edge>
    <edge id="z5" from="a5" to="b5" priority="3">
        <lane id="z5_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="6282.82,92.00 6596.00,92.00"/>
        <lane id="z5_1" index="1" speed="33.33" length="313.18" shape="6282.82,95.20 6596.00,95.20"/>
        <lane id="z5_2" index="2" speed="33.33" length="313.18" shape="6282.82,98.40 6596.00,98.40"/>
    </edge>
    <edge id="z6" from="a6" to="b6" priority="3">
        <lane id="z6_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="7282.82,92.00 7596.00,92.00"/>
        <lane id="z6_1" index="1" speed="33.33" length="313.18" shape="7282.82,95.20 7596.00,95.20"/>
        <lane id="z6_2" index="2" speed="33.33" length="313.18" shape="7282.82,98.40 7596.00,98.40"/>
    </edge>
    <edge id="z7" from="a7" to="b7" priority="3">
        <lane id="z7_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="8282.82,92.00 8596.00,92.00"/>
        <lane id="z7_1" index="1" speed="33.33" length="313.18" shape="8282.82,95.20 8596.00,95.20"/>
        <lane id="z7_2" index="2" speed="33.33" length="313.18" shape="8282.82,98.40 8596.00,98.40"/>
    </edge>
    <edge id="z8" from="a8" to="b8" priority="3">
        <lane id="z8_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="9282.82,92.00 9596.00,92.00"/>
        <lane id="z8_1" index="1" speed="33.33" length="313.18" shape="9282.82,95.20 9596.00,95.20"/>
        <lane id="z8_2" index="2" speed="33.33" length="313.18" shape="9282.82,98.40 9596.00,98.40"/>
    </edge>
    <edge id="z9" from="a9" to="b9" priority="3">
        <lane id="z9_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="10282.82,92.00 10596.00,92.00"/>
        <lane id="z9_1" index="1" speed="33.33" length="313.18" shape="10282.82,95.20 10596.00,95.20"/>
        <lane id="z9_2" index="2" speed="33.33" length="313.18" shape="10282.82,98.40 10596.00,98.40"/>
    </edge>

    <junction id="a1" type="priority" x="2300.00" y="100.00" incLanes="ramp1_0 m0_0 m0_1" intLanes=":a1_0_0 :a1_1_0 :a1_1_1" shape="2282.82,100.00 2282.82,90.40 2281.72,90.38 2281.33,90.34 2280.95,90.26 2280.50,90.12 2279.90,89.93 2278.88,92.96 2279.30,93.60 2279.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="a10" type="priority" x="11300.00" y="100.00" incLanes="ramp10_0 m9_0 m9_1" intLanes=":a10_0_0 :a10_1_0 :a10_1_1" shape="11282.82,100.00 11282.82,90.40 11281.72,90.38 11281.33,90.34 11280.95,90.26 11280.50,90.12 11279.90,89.93 11278.88,92.96 11279.30,93.60 11279.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="a11" type="priority" x="12300.00" y="100.00" incLanes="ramp11_0 m10_0 m10_1" intLanes=":a11_0_0 :a11_1_0 :a11_1_1" shape="12282.82,100.00 12282.82,90.40 12281.72,90.38 12281.33,90.34 12280.95,90.26 12280.50,90.12 12279.90,89.93 12278.88,92.96 12279.30,93.60 12279.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="a12" type="priority" x="13300.00" y="100.00" incLanes="ramp12_0 m11_0 m11_1" intLanes=":a12_0_0 :a12_1_0 :a12_1_1" shape="13282.82,100.00 13282.82,90.40 13281.72,90.38 13281.33,90.34 13280.95,90.26 13280.50,90.12 13279.90,89.93 13278.88,92.96 13279.30,93.60 13279.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="a13" type="priority" x="14300.00" y="100.00" incLanes="ramp13_0 m12_0 m12_1" intLanes=":a13_0_0 :a13_1_0 :a13_1_1" shape="14282.82,100.00 14282.82,90.40 14281.72,90.38 14281.33,90.34 14280.95,90.26 14280.50,90.12 14279.90,89.93 14278.88,92.96 14279.30,93.60 14279.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="a14" type="priority" x="15300.00" y="100.00" incLanes="ramp14_0 m13_0 m13_1" intLanes=":a14_0_0 :a14_1_0 :a14_1_1" shape="15282.82,100.00 15282.82,90.40 15281.72,90.38 15281.33,90.34 15280.95,90.26 15280.50,90.12 15279.90,89.93 15278.88,92.96 15279.30,93.60 15279.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="a15" type="priority" x="16300.00" y="100.00" incLanes="ramp15_0 m14_0 m14_1" intLanes=":a15_0_0 :a15_1_0 :a15_1_1" shape="16282.82,100.00 16282.82,90.40 16281.72,90.38 16281.33,90.34 16280.95,90.26 16280.50,90.12 16279.90,89.93 16278.88,92.96 16279.30,93.60 16279.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="a16" type="priority" x="17300.00" y="100.00" incLanes="ramp16_0 m15_0 m15_1" intLanes=":a16_0_0 :a16_1_0 :a16_1_1" shape="17282.82,100.00 17282.82,90.40 17281.72,90.38 17281.33,90.34 17280.95,90.26 17280.50,90.12 17279.90,89.93 17278.88,92.96 17279.30,93.60 17279.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="a17" type="dead_end" x="18300.00" y="100.00" incLanes="m16_0 m16_1" intLanes="" shape="18300.00,93.60 18300.00,100.00"/>
    <junction id="a2" type="priority" x="3300.00" y="100.00" incLanes="ramp2_0 m1_0 m1_1" intLanes=":a2_0_0 :a2_1_0 :a2_1_1" shape="3282.82,100.00 3282.82,90.40 3281.72,90.38 3281.33,90.34 3280.95,90.26 3280.50,90.12 3279.90,89.93 3278.88,92.96 3279.30,93.60 3279.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="a3" type="priority" x="4300.00" y="100.00" incLanes="ramp3_0 m2_0 m2_1" intLanes=":a3_0_0 :a3_1_0 :a3_1_1" shape="4282.82,100.00 4282.82,90.40 4281.72,90.38 4281.33,90.34 4280.95,90.26 4280.50,90.12 4279.90,89.93 4278.88,92.96 4279.30,93.60 4279.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="a4" type="priority" x="5300.00" y="100.00" incLanes="ramp4_0 m3_0 m3_1" intLanes=":a4_0_0 :a4_1_0 :a4_1_1" shape="5282.82,100.00 5282.82,90.40 5281.72,90.38 5281.33,90.34 5280.95,90.26 5280.50,90.12 5279.90,89.93 5278.88,92.96 5279.30,93.60 5279.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="a5" type="priority" x="6300.00" y="100.00" incLanes="ramp5_0 m4_0 m4_1" intLanes=":a5_0_0 :a5_1_0 :a5_1_1" shape="6282.82,100.00 6282.82,90.40 6281.72,90.38 6281.33,90.34 6280.95,90.26 6280.50,90.12 6279.90,89.93 6278.88,92.96 6279.30,93.60 6279.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="a6" type="priority" x="7300.00" y="100.00" incLanes="ramp6_0 m5_0 m5_1" intLanes=":a6_0_0 :a6_1_0 :a6_1_1" shape="7282.82,100.00 7282.82,90.40 7281.72,90.38 7281.33,90.34 7280.95,90.26 7280.50,90.12 7279.90,89.93 7278.88,92.96 7279.30,93.60 7279.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="a7" type="priority" x="8300.00" y="100.00" incLanes="ramp7_0 m6_0 m6_1" intLanes=":a7_0_0 :a7_1_0 :a7_1_1" shape="8282.82,100.00 8282.82,90.40 8281.72,90.38 8281.33,90.34 8280.95,90.26 8280.50,90.12 8279.90,89.93 8278.88,92.96 8279.30,93.60 8279.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="a8" type="priority" x="9300.00" y="100.00" incLanes="ramp8_0 m7_0 m7_1" intLanes=":a8_0_0 :a8_1_0 :a8_1_1" shape="9282.82,100.00 9282.82,90.40 9281.72,90.38 9281.33,90.34 9280.95,90.26 9280.50,90.12 9279.90,89.93 9278.88,92.96 9279.30,93.60 9279.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="a9" type="priority" x="10300.00" y="100.00" incLanes="ramp9_0 m8_0 m8_1" intLanes=":a9_0_0 :a9_1_0 :a9_1_1" shape="10282.82,100.00 10282.82,90.40 10281.72,90.38 10281.33,90.34 10280.95,90.26 10280.50,90.12 10279.90,89.93 10278.88,92.96 10279.30,93.60 10279.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="b1" type="priority" x="2600.00" y="100.00" incLanes="z1_0 z1_1 z1_2" intLanes=":b1_0_0 :b1_0_1" shape="2604.00,100.00 2604.00,93.60 2600.97,92.77 2599.03,91.23 2597.79,90.64 2596.00,90.40 2596.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="b10" type="priority" x="11600.00" y="100.00" incLanes="z10_0 z10_1 z10_2" intLanes=":b10_0_0 :b10_0_1" shape="11604.00,100.00 11604.00,93.60 11600.97,92.77 11599.03,91.23 11597.79,90.64 11596.00,90.40 11596.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="b11" type="priority" x="12600.00" y="100.00" incLanes="z11_0 z11_1 z11_2" intLanes=":b11_0_0 :b11_0_1" shape="12604.00,100.00 12604.00,93.60 12600.97,92.77 12599.03,91.23 12597.79,90.64 12596.00,90.40 12596.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="b12" type="priority" x="13600.00" y="100.00" incLanes="z12_0 z12_1 z12_2" intLanes=":b12_0_0 :b12_0_1" shape="13604.00,100.00 13604.00,93.60 13600.97,92.77 13599.03,91.23 13597.79,90.64 13596.00,90.40 13596.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="b13" type="priority" x="14600.00" y="100.00" incLanes="z13_0 z13_1 z13_2" intLanes=":b13_0_0 :b13_0_1" shape="14604.00,100.00 14604.00,93.60 14600.97,92.77 14599.03,91.23 14597.79,90.64 14596.00,90.40 14596.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="b14" type="priority" x="15600.00" y="100.00" incLanes="z14_0 z14_1 z14_2" intLanes=":b14_0_0 :b14_0_1" shape="15604.00,100.00 15604.00,93.60 15600.97,92.77 15599.03,91.23 15597.79,90.64 15596.00,90.40 15596.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="b15" type="priority" x="16600.00" y="100.00" incLanes="z15_0 z15_1 z15_2" intLanes=":b15_0_0 :b15_0_1" shape="16604.00,100.00 16604.00,93.60 16600.97,92.77 16599.03,91.23 16597.79,90.64 16596.00,90.40 16596.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="b16" type="priority" x="17600.00" y="100.00" incLanes="z16_0 z16_1 z16_2" intLanes=":b16_0_0 :b16_0_1" shape="17604.00,100.00 17604.00,93.60 17600.97,92.77 17599.03,91.23 17597.79,90.64 17596.00,90.40 17596.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="b2" type="priority" x="3600.00" y="100.00" incLanes="z2_0 z2_1 z2_2" intLanes=":b2_0_0 :b2_0_1" shape="3604.00,100.00 3604.00,93.60 3600.97,92.77 3599.03,91.23 3597.79,90.64 3596.00,90.40 3596.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="b3" type="priority" x="4600.00" y="100.00" incLanes="z3_0 z3_1 z3_2" intLanes=":b3_0_0 :b3_0_1" shape="4604.00,100.00 4604.00,93.60 4600.97,92.77 4599.03,91.23 4597.79,90.64 4596.00,90.40 4596.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="b4" type="priority" x="5600.00" y="100.00" incLanes="z4_0 z4_1 z4_2" intLanes=":b4_0_0 :b4_0_1" shape="5604.00,100.00 5604.00,93.60 5600.97,92.77 5599.03,91.23 5597.79,90.64 5596.00,90.40 5596.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="b5" type="priority" x="6600.00" y="100.00" incLanes="z5_0 z5_1 z5_2" intLanes=":b5_0_0 :b5_0_1" shape="6604.00,100.00 6604.00,93.60 6600.97,92.77 6599.03,91.23 6597.79,90.64 6596.00,90.40 6596.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="b6" type="priority" x="7600.00" y="100.00" incLanes="z6_0 z6_1 z6_2" intLanes=":b6_0_0 :b6_0_1" shape="7604.00,100.00 7604.00,93.60 7600.97,92.77 7599.03,91.23 7597.79,90.64 7596.00,90.40 7596.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="b7" type="priority" x="8600.00" y="100.00" incLanes="z7_0 z7_1 z7_2" intLanes=":b7_0_0 :b7_0_1" shape="8604.00,100.00 8604.00,93.60 8600.97,92.77 8599.03,91.23 8597.79,90.64 8596.00,90.40 8596.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="b8" type="priority" x="9600.00" y="100.00" incLanes="z8_0 z8_1 z8_2" intLanes=":b8_0_0 :b8_0_1" shape="9604.00,100.00 9604.00,93.60 9600.97,92.77 9599.03,91.23 9597.79,90.64 9596.00,90.40 9596.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="b9" type="priority" x="10600.00" y="100.00" incLanes="z9_0 z9_1 z9_2" intLanes=":b9_0_0 :b9_0_1" shape="10604.00,100.00 10604.00,93.60 10600.97,92.77 10599.03,91.23 10597.79,90.64 10596.00,90.40 10596.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="n0" type="dead_end" x="0.00" y="100.00" incLanes="" intLanes="" shape="0.00,100.00 0.00,93.60"/>
    <junction id="r1" type="dead_end" x="2000.00" y="0.00" incLanes="" intLanes="" shape="2000.00,0.00 2001.01,-3.04"/>
    <junction id="r10" type="dead_end" x="11000.00" y="0.00" incLanes="" intLanes="" shape="11000.00,-0.00 11001.01,-3.04"/>
    <junction id="r11" type="dead_end" x="12000.00" y="0.00" incLanes="" intLanes="" shape="12000.00,-0.00 12001.01,-3.04"/>
    <junction id="r12" type="dead_end" x="13000.00" y="0.00" incLanes="" intLanes="" shape="13000.00,-0.00 13001.01,-3.04"/>
    <junction id="r13" type="dead_end" x="14000.00" y="0.00" incLanes="" intLanes="" shape="14000.00,-0.00 14001.01,-3.04"/>
    <junction id="r14" type="dead_end" x="15000.00" y="0.00" incLanes="" intLanes="" shape="15000.00,-0.00 15001.01,-3.04"/>
    <junction id="r15" type="dead_end" x="16000.00" y="0.00" incLanes="" intLanes="" shape="16000.00,-0.00 16001.01,-3.04"/>
    <junction id="r16" type="dead_end" x="17000.00" y="0.00" incLanes="" intLanes="" shape="17000.00,0.00 17001.01,-3.04"/>
    <junction id="r2" type="dead_end" x="3000.00" y="0.00" incLanes="" intLanes="" shape="3000.00,0.00 3001.01,-3.04"/>
    <junction id="r3" type="dead_end" x="4000.00" y="0.00" incLanes="" intLanes="" shape="4000.00,0.00 4001.01,-3.04"/>
    <junction id="r4" type="dead_end" x="5000.00" y="0.00" incLanes="" intLanes="" shape="5000.00,0.00 5001.01,-3.04"/>
    <junction id="r5" type="dead_end" x="6000.00" y="0.00" incLanes="" intLanes="" shape="6000.00,0.00 6001.01,-3.04"/>
    <junction id="r6" type="dead_end" x="7000.00" y="0.00" incLanes="" intLanes="" shape="7000.00,0.00 7001.01,-3.04"/>
    <junction id="r7" type="dead_end" x="8000.00" y="0.00" incLanes="" intLanes="" shape="8000.00,0.00 8001.01,-3.04"/>
    <junction id="r8" type="dead_end" x="9000.00" y="0.00" incLanes="" intLanes="" shape="9000.00,-0.00 9001.01,-3.04"/>
    <junction id="r9" type="dead_end" x="10000.00" y="0.00" incLanes="" intLanes="" shape="10000.00,-0.00 10001.01,-3.04"/>

    <connection from="m0" to="z1" fromLane="0" toLane="1" via=":a1_1_0" dir="s" state="M"/>
    <connection from="m0" to="z1" fromLane="1" toLane="2" via=":a1_1_1" dir="s" state="M"/>
    <connection from="m1" to="z2" fromLane="0" toLane="1" via=":a2_1_0" dir="s" state="M"/>
    <connection from="m1" to="z2" fromLane="1" toLane="2" via=":a2_1_1" dir="s" state="M"/>
    <connection from="m10" to="z11" fromLane="0" toLane="1" via=":a11_1_0" dir="s" state="M"/>
    <connection from="m10" to="z11" fromLane="1" toLane="2" via=":a11_1_1" dir="s" state="M"/>
    <connection from="m11" to="z12" fromLane="0" toLane="1" via=":a12_1_0" dir="s" state="M"/>
    <connection from="m11" to="z12" fromLane="1" toLane="2" via=":a12_1_1" dir="s" state="M"/>
    <connection from="m12" to="z13" fromLane="0" toLane="1" via=":a13_1_0" dir="s" state="M"/>
    <connection from="m12" to="z13" fromLane="1" toLane="2" via=":a13_1_1" dir="s" state="M"/>
    <connection from="m13" to="z14" fromLane="0" toLane="1" via=":a14_1_0" dir="s" state="M"/>
    <connection from="m13" to="z14" fromLane="1" toLane="2" via=":a14_1_1" dir="s" state="M"/>
    <connection from="m14" to="z15" fromLane="0" toLane="1" via=":a15_1_0" dir="s" state="M"/>
    <connection from="m14" to="z15" fromLane="1" toLane="2" via=":a15_1_1" dir="s" state="M"/>
    <connection from="m15" to="z16" fromLane="0" toLane="1" via=":a16_1_0" dir="s" state="M"/>
    <connection from="m15" to="z16" fromLane="1" toLane="2" via=":a16_1_1" dir="s" state="M"/>
    <connection from="m2" to="z3" fromLane="0" toLane="1" via=":a3_1_0" dir="s" state="M"/>
    <connection from="m2" to="z3" fromLane="1" toLane="2" via=":a3_1_1" dir="s" state="M"/>
    <connection from="m3" to="z4" fromLane="0" toLane="1" via=":a4_1_0" dir="s" state="M"/>
    <connection from="m3" to="z4" fromLane="1" toLane="2" via=":a4_1_1" dir="s" state="M"/>
    <connection from="m4" to="z5" fromLane="0" toLane="1" via=":a5_1_0" dir="s" state="M"/>
    <connection from="m4" to="z5" fromLane="1" toLane="2" via=":a5_1_1" dir="s" state="M"/>
    <connection from="m5" to="z6" fromLane="0" toLane="1" via=":a6_1_0" dir="s" state="M"/>
    <connection from="m5" to="z6" fromLane="1" toLane="2" via=":a6_1_1" dir="s" state="M"/>
    <connection from="m6" to="z7" fromLane="0" toLane="1" via=":a7_1_0" dir="s" state="M"/>
    <connection from="m6" to="z7" fromLane="1" toLane="2" via=":a7_1_1" dir="s" state="M"/>
    <connection from="m7" to="z8" fromLane="0" toLane="1" via=":a8_1_0" dir="s" state="M"/>
    <connection from="m7" to="z8" fromLane="1" toLane="2" via=":a8_1_1" dir="s" state="M"/>
    <connection from="m8" to="z9" fromLane="0" toLane="1" via=":a9_1_0" dir="s" state="M"/>
    <connection from="m8" to="z9" fromLane="1" toLane="2" via=":a9_1_1" dir="s" state="M"/>
    <connection from="m9" to="z10" fromLane="0" toLane="1" via=":a10_1_0" dir="s" state="M"/>
    <connection from="m9" to="z10" fromLane="1" toLane="2" via=":a10_1_1" dir="s" state="M"/>
    <connection from="ramp1" to="z1" fromLane="0" toLane="0" via=":a1_0_0" dir="s" state="M"/>
    <connection from="ramp10" to="z10" fromLane="0" toLane="0" via=":a10_0_0" dir="s" state="M"/>
    <connection from="ramp11" to="z11" fromLane="0" toLane="0" via=":a11_0_0" dir="s" state="M"/>
    <connection from="ramp12" to="z12" fromLane="0" toLane="0" via=":a12_0_0" dir="s" state="M"/>
    <connection from="ramp13" to="z13" fromLane="0" toLane="0" via=":a13_0_0" dir="s" state="M"/>
    <connection from="ramp14" to="z14" fromLane="0" toLane="0" via=":a14_0_0" dir="s" state="M"/>
    <connection from="ramp15" to="z15" fromLane="0" toLane="0" via=":a15_0_0" dir="s" state="M"/>
    <connection from="ramp16" to="z16" fromLane="0" toLane="0" via=":a16_0_0" dir="s" state="M"/>
    <connection from="ramp2" to="z2" fromLane="0" toLane="0" via=":a2_0_0" dir="s" state="M"/>
    <connection from="ramp3" to="z3" fromLane="0" toLane="0" via=":a3_0_0" dir="s" state="M"/>
    <connection from="ramp4" to="z4" fromLane="0" toLane="0" via=":a4_0_0" dir="s" state="M"/>
    <connection from="ramp5" to="z5" fromLane="0" toLane="0" via=":a5_0_0" dir="s" state="M"/>
    <connection from="ramp6" to="z6" fromLane="0" toLane="0" via=":a6_0_0" dir="s" state="M"/>
    <connection from="ramp7" to="z7" fromLane="0" toLane="0" via=":a7_0_0" dir="s" state="M"/>
    <connection from="ramp8" to="z8" fromLane="0" toLane="0" via=":a8_0_0" dir="s" state="M"/>
    <connection from="ramp9" to="z9" fromLane="0" toLane="0" via=":a9_0_0" dir="s" state="M"/>
    <connection from="z1" to="m1" fromLane="1" toLane="0" via=":b1_0_0" dir="s" state="M"/>
    <connection from="z1" to="m1" fromLane="2" toLane="1" via=":b1_0_1" dir="s" state="M"/>
    <connection from="z10" to="m10" fromLane="1" toLane="0" via=":b10_0_0" dir="s" state="M"/>
    <connection from="z10" to="m10" fromLane="2" toLane="1" via=":b10_0_1" dir="s" state="M"/>
    <connection from="z11" to="m11" fromLane="1" toLane="0" via=":b11_0_0" dir="s" state="M"/>
    <connection from="z11" to="m11" fromLane="2" toLane="1" via=":b11_0_1" dir="s" state="M"/>
    <connection from="z12" to="m12" fromLane="1" toLane="0" via=":b12_0_0" dir="s" state="M"/>
    <connection from="z12" to="m12" fromLane="2" toLane="1" via=":b12_0_1" dir="s" state="M"/>
    <connection from="z13" to="m13" fromLane="1" toLane="0" via=":b13_0_0" dir="s" state="M"/>
    <connection from="z13" to="m13" fromLane="2" toLane="1" via=":b13_0_1" dir="s" state="M"/>
    <connection from="z14" to="m14" fromLane="1" toLane="0" via=":b14_0_0" dir="s" state="M"/>
    <connection from="z14" to="m14" fromLane="2" toLane="1" via=":b14_0_1" dir="s" state="M"/>
    <connection from="z15" to="m15" fromLane="1" toLane="0" via=":b15_0_0" dir="s" state="M"/>
    <connection from="z15" to="m15" fromLane="2" toLane="1" via=":b15_0_1" dir="s" state="M"/>
    <connection from="z16" to="m16" fromLane="1" toLane="0" via=":b16_0_0" dir="s" state="M"/>
    <connection from="z16" to="m16" fromLane="2" toLane="1" via=":b16_0_1" dir="s" state="M"/>
    <connection from="z2" to="m2" fromLane="1" toLane="0" via=":b2_0_0" dir="s" state="M"/>
    <connection from="z2" to="m2" fromLane="2" toLane="1" via=":b2_0_1" dir="s" state="M"/>
    <connection from="z3" to="m3" fromLane="1" toLane="0" via=":b3_0_0" dir="s" state="M"/>
    <connection from="z3" to="m3" fromLane="2" toLane="1" via=":b3_0_1" dir="s" state="M"/>
    <connection from="z4" to="m4" fromLane="1" toLane="0" via=":b4_0_0" dir="s" state="M"/>
    <connection from="z4" to="m4" fromLane="2" toLane="1" via=":b4_0_1" dir="s" state="M"/>
    <connection from="z5" to="m5" fromLane="1" toLane="0" via=":b5_0_0" dir="s" state="M"/>
    <connection from="z5" to="m5" fromLane="2" toLane="1" via=":b5_0_1" dir="s" state="M"/>
    <connection from="z6" to="m6" fromLane="1" toLane="0" via=":b6_0_0" dir="s" state="M"/>
    <connection from="z6" to="m6" fromLane="2" toLane="1" via=":b6_0_1" dir="s" state="M"/>
    <connection from="z7" to="m7" fromLane="1" toLane="0" via=":b7_0_0" dir="s" state="M"/>
    <connection from="z7" to="m7" fromLane="2" toLane="1" via=":b7_0_1" dir="s" state="M"/>
    <connection from="z8" to="m8" fromLane="1" toLane="0" via=":b8_0_0" dir="s" state="M"/>
    <connection from="z8" to="m8" fromLane="2" toLane="1" via=":b8_0_1" dir="s" state="M"/>
    <connection from="z9" to="m9" fromLane="1" toLane="0" via=":b9_0_0" dir="s" state="M"/>
    <connection from="z9" to="m9" fromLane="2" toLane="1" via=":b9_0_1" dir="s" state="M"/>

    <connection from=":a1_0" to="z1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":a1_1" to="z1" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":a1_1" to="z1" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":a10_0" to="z10" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":a10_1" to="z10" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":a10_1" to="z10" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":a11_0" to="z11" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":a11_1" to="z11" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":a11_1" to="z11" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":a12_0" to="z12" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":a12_1" to="z12" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":a12_1" to="z12" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":a13_0" to="z13" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":a13_1" to="z13" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":a13_1" to="z13" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":a14_0" to="z14" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":a14_1" to="z14" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":a14_1" to="z14" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":a15_0" to="z15" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":a15_1" to="z15" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":a15_1" to="z15" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":a16_0" to="z16" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":a16_1" to="z16" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":a16_1" to="z16" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":a2_0" to="z2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":a2_1" to="z2" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":a2_1" to="z2" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":a3_0" to="z3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":a3_1" to="z3" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":a3_1" to="z3" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":a4_0" to="z4" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":a4_1" to="z4" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":a4_1" to="z4" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":a5_0" to="z5" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":a5_1" to="z5" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":a5_1" to="z5" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":a6_0" to="z6" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":a6_1" to="z6" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":a6_1" to="z6" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":a7_0" to="z7" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":a7_1" to="z7" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":a7_1" to="z7" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":a8_0" to="z8" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":a8_1" to="z8" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":a8_1" to="z8" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":a9_0" to="z9" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":a9_1" to="z9" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":a9_1" to="z9" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":b1_0" to="m1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":b1_0" to="m1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":b10_0" to="m10" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":b10_0" to="m10" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":b11_0" to="m11" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":b11_0" to="m11" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":b12_0" to="m12" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":b12_0" to="m12" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":b13_0" to="m13" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":b13_0" to="m13" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":b14_0" to="m14" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":b14_0" to="m14" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":b15_0" to="m15" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":b15_0" to="m15" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":b16_0" to="m16" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":b16_0" to="m16" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":b2_0" to="m2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":b2_0" to="m2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":b3_0" to="m3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":b3_0" to="m3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":b4_0" to="m4" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":b4_0" to="m4" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":b5_0" to="m5" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":b5_0" to="m5" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":b6_0" to="m6" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":b6_0" to="m6" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":b7_0" to="m7" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":b7_0" to="m7" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":b8_0" to="m8" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":b8_0" to="m8" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":b9_0" to="m9" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":b9_0" to="m9" fromLane="1" toLane="1" dir="s" state="M"/>

</net>
