<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-18T07:35:55.808756+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="onramps.nod.xml"/>
        <edge-files value="onramps.edg.xml"/>
        <connection-files value="onramps.con.xml"/>
    </input>

    <output>
        <output-file value="onramps.net.xml"/>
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
        <lane id=":a1_0_0" index="0" speed="18.05" length="3.50" shape="1779.39,91.44 1780.38,91.76 1781.07,91.93 1781.78,91.99 1782.82,92.00"/>
    </edge>
    <edge id=":a1_1" function="internal">
        <lane id=":a1_1_0" index="0" speed="33.33" length="3.52" shape="1779.30,95.20 1782.82,95.20"/>
        <lane id=":a1_1_1" index="1" speed="33.33" length="3.52" shape="1779.30,98.40 1782.82,98.40"/>
    </edge>
    <edge id=":a10_0" function="internal">
        <lane id=":a10_0_0" index="0" speed="18.05" length="3.50" shape="15279.39,91.44 15280.38,91.76 15281.07,91.93 15281.78,91.99 15282.82,92.00"/>
    </edge>
    <edge id=":a10_1" function="internal">
        <lane id=":a10_1_0" index="0" speed="33.33" length="3.52" shape="15279.30,95.20 15282.82,95.20"/>
        <lane id=":a10_1_1" index="1" speed="33.33" length="3.52" shape="15279.30,98.40 15282.82,98.40"/>
    </edge>
    <edge id=":a11_0" function="internal">
        <lane id=":a11_0_0" index="0" speed="18.05" length="3.50" shape="16779.39,91.44 16780.38,91.76 16781.07,91.93 16781.78,91.99 16782.82,92.00"/>
    </edge>
    <edge id=":a11_1" function="internal">
        <lane id=":a11_1_0" index="0" speed="33.33" length="3.52" shape="16779.30,95.20 16782.82,95.20"/>
        <lane id=":a11_1_1" index="1" speed="33.33" length="3.52" shape="16779.30,98.40 16782.82,98.40"/>
    </edge>
    <edge id=":a2_0" function="internal">
        <lane id=":a2_0_0" index="0" speed="18.05" length="3.50" shape="3279.39,91.44 3280.38,91.76 3281.07,91.93 3281.78,91.99 3282.82,92.00"/>
    </edge>
    <edge id=":a2_1" function="internal">
        <lane id=":a2_1_0" index="0" speed="33.33" length="3.52" shape="3279.30,95.20 3282.82,95.20"/>
        <lane id=":a2_1_1" index="1" speed="33.33" length="3.52" shape="3279.30,98.40 3282.82,98.40"/>
    </edge>
    <edge id=":a3_0" function="internal">
        <lane id=":a3_0_0" index="0" speed="18.05" length="3.50" shape="4779.39,91.44 4780.38,91.76 4781.07,91.93 4781.78,91.99 4782.82,92.00"/>
    </edge>
    <edge id=":a3_1" function="internal">
        <lane id=":a3_1_0" index="0" speed="33.33" length="3.52" shape="4779.30,95.20 4782.82,95.20"/>
        <lane id=":a3_1_1" index="1" speed="33.33" length="3.52" shape="4779.30,98.40 4782.82,98.40"/>
    </edge>
    <edge id=":a4_0" function="internal">
        <lane id=":a4_0_0" index="0" speed="18.05" length="3.50" shape="6279.39,91.44 6280.38,91.76 6281.07,91.93 6281.78,91.99 6282.82,92.00"/>
    </edge>
    <edge id=":a4_1" function="internal">
        <lane id=":a4_1_0" index="0" speed="33.33" length="3.52" shape="6279.30,95.20 6282.82,95.20"/>
        <lane id=":a4_1_1" index="1" speed="33.33" length="3.52" shape="6279.30,98.40 6282.82,98.40"/>
    </edge>
    <edge id=":a5_0" function="internal">
        <lane id=":a5_0_0" index="0" speed="18.05" length="3.50" shape="7779.39,91.44 7780.38,91.76 7781.07,91.93 7781.78,91.99 7782.82,92.00"/>
    </edge>
    <edge id=":a5_1" function="internal">
        <lane id=":a5_1_0" index="0" speed="33.33" length="3.52" shape="7779.30,95.20 7782.82,95.20"/>
        <lane id=":a5_1_1" index="1" speed="33.33" length="3.52" shape="7779.30,98.40 7782.82,98.40"/>
    </edge>
    <edge id=":a6_0" function="internal">
        <lane id=":a6_0_0" index="0" speed="18.05" length="3.50" shape="9279.39,91.44 9280.38,91.76 9281.07,91.93 9281.78,91.99 9282.82,92.00"/>
    </edge>
    <edge id=":a6_1" function="internal">
        <lane id=":a6_1_0" index="0" speed="33.33" length="3.52" shape="9279.30,95.20 9282.82,95.20"/>
        <lane id=":a6_1_1" index="1" speed="33.33" length="3.52" shape="9279.30,98.40 9282.82,98.40"/>
    </edge>
    <edge id=":a7_0" function="internal">
        <lane id=":a7_0_0" index="0" speed="18.05" length="3.50" shape="10779.39,91.44 10780.38,91.76 10781.07,91.93 10781.78,91.99 10782.82,92.00"/>
    </edge>
    <edge id=":a7_1" function="internal">
        <lane id=":a7_1_0" index="0" speed="33.33" length="3.52" shape="10779.30,95.20 10782.82,95.20"/>
        <lane id=":a7_1_1" index="1" speed="33.33" length="3.52" shape="10779.30,98.40 10782.82,98.40"/>
    </edge>
    <edge id=":a8_0" function="internal">
        <lane id=":a8_0_0" index="0" speed="18.05" length="3.50" shape="12279.39,91.44 12280.38,91.76 12281.07,91.93 12281.78,91.99 12282.82,92.00"/>
    </edge>
    <edge id=":a8_1" function="internal">
        <lane id=":a8_1_0" index="0" speed="33.33" length="3.52" shape="12279.30,95.20 12282.82,95.20"/>
        <lane id=":a8_1_1" index="1" speed="33.33" length="3.52" shape="12279.30,98.40 12282.82,98.40"/>
    </edge>
    <edge id=":a9_0" function="internal">
        <lane id=":a9_0_0" index="0" speed="18.05" length="3.50" shape="13779.39,91.44 13780.38,91.76 13781.07,91.93 13781.78,91.99 13782.82,92.00"/>
    </edge>
    <edge id=":a9_1" function="internal">
        <lane id=":a9_1_0" index="0" speed="33.33" length="3.52" shape="13779.30,95.20 13782.82,95.20"/>
        <lane id=":a9_1_1" index="1" speed="33.33" length="3.52" shape="13779.30,98.40 13782.82,98.40"/>
    </edge>
    <edge id=":b1_0" function="internal">
        <lane id=":b1_0_0" index="0" speed="33.33" length="8.00" shape="2096.00,95.20 2104.00,95.20"/>
        <lane id=":b1_0_1" index="1" speed="33.33" length="8.00" shape="2096.00,98.40 2104.00,98.40"/>
    </edge>
    <edge id=":b10_0" function="internal">
        <lane id=":b10_0_0" index="0" speed="33.33" length="8.00" shape="15596.00,95.20 15604.00,95.20"/>
        <lane id=":b10_0_1" index="1" speed="33.33" length="8.00" shape="15596.00,98.40 15604.00,98.40"/>
    </edge>
    <edge id=":b11_0" function="internal">
        <lane id=":b11_0_0" index="0" speed="33.33" length="8.00" shape="17096.00,95.20 17104.00,95.20"/>
        <lane id=":b11_0_1" index="1" speed="33.33" length="8.00" shape="17096.00,98.40 17104.00,98.40"/>
    </edge>
    <edge id=":b2_0" function="internal">
        <lane id=":b2_0_0" index="0" speed="33.33" length="8.00" shape="3596.00,95.20 3604.00,95.20"/>
        <lane id=":b2_0_1" index="1" speed="33.33" length="8.00" shape="3596.00,98.40 3604.00,98.40"/>
    </edge>
    <edge id=":b3_0" function="internal">
        <lane id=":b3_0_0" index="0" speed="33.33" length="8.00" shape="5096.00,95.20 5104.00,95.20"/>
        <lane id=":b3_0_1" index="1" speed="33.33" length="8.00" shape="5096.00,98.40 5104.00,98.40"/>
    </edge>
    <edge id=":b4_0" function="internal">
        <lane id=":b4_0_0" index="0" speed="33.33" length="8.00" shape="6596.00,95.20 6604.00,95.20"/>
        <lane id=":b4_0_1" index="1" speed="33.33" length="8.00" shape="6596.00,98.40 6604.00,98.40"/>
    </edge>
    <edge id=":b5_0" function="internal">
        <lane id=":b5_0_0" index="0" speed="33.33" length="8.00" shape="8096.00,95.20 8104.00,95.20"/>
        <lane id=":b5_0_1" index="1" speed="33.33" length="8.00" shape="8096.00,98.40 8104.00,98.40"/>
    </edge>
    <edge id=":b6_0" function="internal">
        <lane id=":b6_0_0" index="0" speed="33.33" length="8.00" shape="9596.00,95.20 9604.00,95.20"/>
        <lane id=":b6_0_1" index="1" speed="33.33" length="8.00" shape="9596.00,98.40 9604.00,98.40"/>
    </edge>
    <edge id=":b7_0" function="internal">
        <lane id=":b7_0_0" index="0" speed="33.33" length="8.00" shape="11096.00,95.20 11104.00,95.20"/>
        <lane id=":b7_0_1" index="1" speed="33.33" length="8.00" shape="11096.00,98.40 11104.00,98.40"/>
    </edge>
    <edge id=":b8_0" function="internal">
        <lane id=":b8_0_0" index="0" speed="33.33" length="8.00" shape="12596.00,95.20 12604.00,95.20"/>
        <lane id=":b8_0_1" index="1" speed="33.33" length="8.00" shape="12596.00,98.40 12604.00,98.40"/>
    </edge>
    <edge id=":b9_0" function="internal">
        <lane id=":b9_0_0" index="0" speed="33.33" length="8.00" shape="14096.00,95.20 14104.00,95.20"/>
        <lane id=":b9_0_1" index="1" speed="33.33" length="8.00" shape="14096.00,98.40 14104.00,98.40"/>
    </edge>

    <edge id="m0" from="n0" to="a1" priority="3">
        <lane id="m0_0" index="0" speed="33.33" length="1779.30" shape="0.00,95.20 1779.30,95.20"/>
        <lane id="m0_1" index="1" speed="33.33" length="1779.30" shape="0.00,98.40 1779.30,98.40"/>
    </edge>
    <edge id="m1" from="b1" to="a2" priority="3">
        <lane id="m1_0" index="0" speed="33.33" length="1175.30" shape="2104.00,95.20 3279.30,95.20"/>
        <lane id="m1_1" index="1" speed="33.33" length="1175.30" shape="2104.00,98.40 3279.30,98.40"/>
    </edge>
    <edge id="m10" from="b10" to="a11" priority="3">
        <lane id="m10_0" index="0" speed="33.33" length="1175.30" shape="15604.00,95.20 16779.30,95.20"/>
        <lane id="m10_1" index="1" speed="33.33" length="1175.30" shape="15604.00,98.40 16779.30,98.40"/>
    </edge>
    <edge id="m11" from="b11" to="a12" priority="3">
        <lane id="m11_0" index="0" speed="33.33" length="1196.00" shape="17104.00,95.20 18300.00,95.20"/>
        <lane id="m11_1" index="1" speed="33.33" length="1196.00" shape="17104.00,98.40 18300.00,98.40"/>
    </edge>
    <edge id="m2" from="b2" to="a3" priority="3">
        <lane id="m2_0" index="0" speed="33.33" length="1175.30" shape="3604.00,95.20 4779.30,95.20"/>
        <lane id="m2_1" index="1" speed="33.33" length="1175.30" shape="3604.00,98.40 4779.30,98.40"/>
    </edge>
    <edge id="m3" from="b3" to="a4" priority="3">
        <lane id="m3_0" index="0" speed="33.33" length="1175.30" shape="5104.00,95.20 6279.30,95.20"/>
        <lane id="m3_1" index="1" speed="33.33" length="1175.30" shape="5104.00,98.40 6279.30,98.40"/>
    </edge>
    <edge id="m4" from="b4" to="a5" priority="3">
        <lane id="m4_0" index="0" speed="33.33" length="1175.30" shape="6604.00,95.20 7779.30,95.20"/>
        <lane id="m4_1" index="1" speed="33.33" length="1175.30" shape="6604.00,98.40 7779.30,98.40"/>
    </edge>
    <edge id="m5" from="b5" to="a6" priority="3">
        <lane id="m5_0" index="0" speed="33.33" length="1175.30" shape="8104.00,95.20 9279.30,95.20"/>
        <lane id="m5_1" index="1" speed="33.33" length="1175.30" shape="8104.00,98.40 9279.30,98.40"/>
    </edge>
    <edge id="m6" from="b6" to="a7" priority="3">
        <lane id="m6_0" index="0" speed="33.33" length="1175.30" shape="9604.00,95.20 10779.30,95.20"/>
        <lane id="m6_1" index="1" speed="33.33" length="1175.30" shape="9604.00,98.40 10779.30,98.40"/>
    </edge>
    <edge id="m7" from="b7" to="a8" priority="3">
        <lane id="m7_0" index="0" speed="33.33" length="1175.30" shape="11104.00,95.20 12279.30,95.20"/>
        <lane id="m7_1" index="1" speed="33.33" length="1175.30" shape="11104.00,98.40 12279.30,98.40"/>
    </edge>
    <edge id="m8" from="b8" to="a9" priority="3">
        <lane id="m8_0" index="0" speed="33.33" length="1175.30" shape="12604.00,95.20 13779.30,95.20"/>
        <lane id="m8_1" index="1" speed="33.33" length="1175.30" shape="12604.00,98.40 13779.30,98.40"/>
    </edge>
    <edge id="m9" from="b9" to="a10" priority="3">
        <lane id="m9_0" index="0" speed="33.33" length="1175.30" shape="14104.00,95.20 15279.30,95.20"/>
        <lane id="m9_1" index="1" speed="33.33" length="1175.30" shape="14104.00,98.40 15279.30,98.40"/>
    </edge>
    <edge id="ramp1" from="r1" to="a1" priority="1">
        <lane id="ramp1_0" index="0" speed="25.00" length="293.97" shape="1500.51,-1.52 1779.39,91.44"/>
    </edge>
    <edge id="ramp10" from="r10" to="a10" priority="1">
        <lane id="ramp10_0" index="0" speed="25.00" length="293.97" shape="15000.51,-1.52 15279.39,91.44"/>
    </edge>
    <edge id="ramp11" from="r11" to="a11" priority="1">
        <lane id="ramp11_0" index="0" speed="25.00" length="293.97" shape="16500.51,-1.52 16779.39,91.44"/>
    </edge>
    <edge id="ramp2" from="r2" to="a2" priority="1">
        <lane id="ramp2_0" index="0" speed="25.00" length="293.97" shape="3000.51,-1.52 3279.39,91.44"/>
    </edge>
    <edge id="ramp3" from="r3" to="a3" priority="1">
        <lane id="ramp3_0" index="0" speed="25.00" length="293.97" shape="4500.51,-1.52 4779.39,91.44"/>
    </edge>
    <edge id="ramp4" from="r4" to="a4" priority="1">
        <lane id="ramp4_0" index="0" speed="25.00" length="293.97" shape="6000.51,-1.52 6279.39,91.44"/>
    </edge>
    <edge id="ramp5" from="r5" to="a5" priority="1">
        <lane id="ramp5_0" index="0" speed="25.00" length="293.97" shape="7500.51,-1.52 7779.39,91.44"/>
    </edge>
    <edge id="ramp6" from="r6" to="a6" priority="1">
        <lane id="ramp6_0" index="0" speed="25.00" length="293.97" shape="9000.51,-1.52 9279.39,91.44"/>
    </edge>
    <edge id="ramp7" from="r7" to="a7" priority="1">
        <lane id="ramp7_0" index="0" speed="25.00" length="293.97" shape="10500.51,-1.52 10779.39,91.44"/>
    </edge>
    <edge id="ramp8" from="r8" to="a8" priority="1">
        <lane id="ramp8_0" index="0" speed="25.00" length="293.97" shape="12000.51,-1.52 12279.39,91.44"/>
    </edge>
    <edge id="ramp9" from="r9" to="a9" priority="1">
        <lane id="ramp9_0" index="0" speed="25.00" length="293.97" shape="13500.51,-1.52 13779.39,91.44"/>
    </edge>
    <edge id="z1" from="a1" to="b1" priority="3">
        <lane id="z1_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="1782.82,92.00 2096.00,92.00"/>
        <lane id="z1_1" index="1" speed="33.33" length="313.18" shape="1782.82,95.20 2096.00,95.20"/>
        <lane id="z1_2" index="2" speed="33.33" length="313.18" shape="1782.82,98.40 2096.00,98.40"/>
    </edge>
    <edge id="z10" from="a10" to="b10" priority="3">
        <lane id="z10_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="15282.82,92.00 15596.00,92.00"/>
        <lane id="z10_1" index="1" speed="33.33" length="313.18" shape="15282.82,95.20 15596.00,95.20"/>
        <lane id="z10_2" index="2" speed="33.33" length="313.18" shape="15282.82,98.40 15596.00,98.40"/>
    </edge>
    <edge id="z11" from="a11" to="b11" priority="3">
        <lane id="z11_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="16782.82,92.00 17096.00,92.00"/>
        <lane id="z11_1" index="1" speed="33.33" length="313.18" shape="16782.82,95.20 17096.00,95.20"/>
        <lane id="z11_2" index="2" speed="33.33" length="313.18" shape="16782.82,98.40 17096.00,98.40"/>
    </edge>
    <edge id="z2" from="a2" to="b2" priority="3">
        <lane id="z2_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="3282.82,92.00 3596.00,92.00"/>
        <lane id="z2_1" index="1" speed="33.33" length="313.18" shape="3282.82,95.20 3596.00,95.20"/>
        <lane id="z2_2" index="2" speed="33.33" length="313.18" shape="3282.82,98.40 3596.00,98.40"/>
    </edge>
    <edge id="z3" from="a3" to="b3" priority="3">
        <lane id="z3_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="4782.82,92.00 5096.00,92.00"/>
        <lane id="z3_1" index="1" speed="33.33" length="313.18" shape="4782.82,95.20 5096.00,95.20"/>
        <lane id="z3_2" index="2" speed="33.33" length="313.18" shape="4782.82,98.40 5096.00,98.40"/>
    </edge>
    <edge id="z4" from="a4" to="b4" priority="3">
        <lane id="z4_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="6282.82,92.00 6596.00,92.00"/>
        <lane id="z4_1" index="1" speed="33.33" length="313.18" shape="6282.82,95.20 6596.00,95.20"/>
        <lane id="z4_2" index="2" speed="33.33" length="313.18" shape="6282.82,98.40 6596.00,98.40"/>
    </edge>
    <edge id="z5" from="a5" to="b5" priority="3">
        <lane id="z5_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="7782.82,92.00 8096.00,92.00"/>
        <lane id="z5_1" index="1" speed="33.33" length="313.18" shape="7782.82,95.20 8096.00,95.20"/>
        <lane id="z5_2" index="2" speed="33.33" length="313.18" shape="7782.82,98.40 8096.00,98.40"/>
    </edge>
    <edge id="z6" from="a6" to="b6" priority="3">
        <lane id="z6_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="9282.82,92.00 9596.00,92.00"/>
        <lane id="z6_1" index="1" speed="33.33" length="313.18" shape="9282.82,95.20 9596.00,95.20"/>
        <lane id="z6_2" index="2" speed="33.33" length="313.18" shape="9282.82,98.40 9596.00,98.40"/>
    </edge>
    <edge id="z7" from="a7" to="b7" priority="3">
        <lane id="z7_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="10782.82,92.00 11096.00,92.00"/>
        <lane id="z7_1" index="1" speed="33.33" length="313.18" shape="10782.82,95.20 11096.00,95.20"/>
        <lane id="z7_2" index="2" speed="33.33" length="313.18" shape="10782.82,98.40 11096.00,98.40"/>
    </edge>
    <edge id="z8" from="a8" to="b8" priority="3">
        <lane id="z8_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="12282.82,92.00 12596.00,92.00"/>
        <lane id="z8_1" index="1" speed="33.33" length="313.18" shape="12282.82,95.20 12596.00,95.20"/>
        <lane id="z8_2" index="2" speed="33.33" length="313.18" shape="12282.82,98.40 12596.00,98.40"/>
    </edge>
    <edge id="z9" from="a9" to="b9" priority="3">
        <lane id="z9_0" index="0" speed="33.33" length="313.18" acceleration="1" shape="13782.82,92.00 14096.00,92.00"/>
        <lane id="z9_1" index="1" speed="33.33" length="313.18" shape="13782.82,95.20 14096.00,95.20"/>
        <lane id="z9_2" index="2" speed="33.33" length="313.18" shape="13782.82,98.40 14096.00,98.40"/>
    </edge>

    <junction id="a1" type="priority" x="1800.00" y="100.00" incLanes="ramp1_0 m0_0 m0_1" intLanes=":a1_0_0 :a1_1_0 :a1_1_1" shape="1782.82,100.00 1782.82,90.40 1781.72,90.38 1781.33,90.34 1780.95,90.26 1780.50,90.12 1779.90,89.93 1778.88,92.96 1779.30,93.60 1779.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="a10" type="priority" x="15300.00" y="100.00" incLanes="ramp10_0 m9_0 m9_1" intLanes=":a10_0_0 :a10_1_0 :a10_1_1" shape="15282.82,100.00 15282.82,90.40 15281.72,90.38 15281.33,90.34 15280.95,90.26 15280.50,90.12 15279.90,89.93 15278.88,92.96 15279.30,93.60 15279.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="a11" type="priority" x="16800.00" y="100.00" incLanes="ramp11_0 m10_0 m10_1" intLanes=":a11_0_0 :a11_1_0 :a11_1_1" shape="16782.82,100.00 16782.82,90.40 16781.72,90.38 16781.33,90.34 16780.95,90.26 16780.50,90.12 16779.90,89.93 16778.88,92.96 16779.30,93.60 16779.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="a12" type="dead_end" x="18300.00" y="100.00" incLanes="m11_0 m11_1" intLanes="" shape="18300.00,93.60 18300.00,100.00"/>
    <junction id="a2" type="priority" x="3300.00" y="100.00" incLanes="ramp2_0 m1_0 m1_1" intLanes=":a2_0_0 :a2_1_0 :a2_1_1" shape="3282.82,100.00 3282.82,90.40 3281.72,90.38 3281.33,90.34 3280.95,90.26 3280.50,90.12 3279.90,89.93 3278.88,92.96 3279.30,93.60 3279.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="a3" type="priority" x="4800.00" y="100.00" incLanes="ramp3_0 m2_0 m2_1" intLanes=":a3_0_0 :a3_1_0 :a3_1_1" shape="4782.82,100.00 4782.82,90.40 4781.72,90.38 4781.33,90.34 4780.95,90.26 4780.50,90.12 4779.90,89.93 4778.88,92.96 4779.30,93.60 4779.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="a4" type="priority" x="6300.00" y="100.00" incLanes="ramp4_0 m3_0 m3_1" intLanes=":a4_0_0 :a4_1_0 :a4_1_1" shape="6282.82,100.00 6282.82,90.40 6281.72,90.38 6281.33,90.34 6280.95,90.26 6280.50,90.12 6279.90,89.93 6278.88,92.96 6279.30,93.60 6279.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="a5" type="priority" x="7800.00" y="100.00" incLanes="ramp5_0 m4_0 m4_1" intLanes=":a5_0_0 :a5_1_0 :a5_1_1" shape="7782.82,100.00 7782.82,90.40 7781.72,90.38 7781.33,90.34 7780.95,90.26 7780.50,90.12 7779.90,89.93 7778.88,92.96 7779.30,93.60 7779.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="a6" type="priority" x="9300.00" y="100.00" incLanes="ramp6_0 m5_0 m5_1" intLanes=":a6_0_0 :a6_1_0 :a6_1_1" shape="9282.82,100.00 9282.82,90.40 9281.72,90.38 9281.33,90.34 9280.95,90.26 9280.50,90.12 9279.90,89.93 9278.88,92.96 9279.30,93.60 9279.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="a7" type="priority" x="10800.00" y="100.00" incLanes="ramp7_0 m6_0 m6_1" intLanes=":a7_0_0 :a7_1_0 :a7_1_1" shape="10782.82,100.00 10782.82,90.40 10781.72,90.38 10781.33,90.34 10780.95,90.26 10780.50,90.12 10779.90,89.93 10778.88,92.96 10779.30,93.60 10779.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="a8" type="priority" x="12300.00" y="100.00" incLanes="ramp8_0 m7_0 m7_1" intLanes=":a8_0_0 :a8_1_0 :a8_1_1" shape="12282.82,100.00 12282.82,90.40 12281.72,90.38 12281.33,90.34 12280.95,90.26 12280.50,90.12 12279.90,89.93 12278.88,92.96 12279.30,93.60 12279.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="a9" type="priority" x="13800.00" y="100.00" incLanes="ramp9_0 m8_0 m8_1" intLanes=":a9_0_0 :a9_1_0 :a9_1_1" shape="13782.82,100.00 13782.82,90.40 13781.72,90.38 13781.33,90.34 13780.95,90.26 13780.50,90.12 13779.90,89.93 13778.88,92.96 13779.30,93.60 13779.30,100.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="b1" type="priority" x="2100.00" y="100.00" incLanes="z1_0 z1_1 z1_2" intLanes=":b1_0_0 :b1_0_1" shape="2104.00,100.00 2104.00,93.60 2100.97,92.77 2099.03,91.23 2097.79,90.64 2096.00,90.40 2096.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="b10" type="priority" x="15600.00" y="100.00" incLanes="z10_0 z10_1 z10_2" intLanes=":b10_0_0 :b10_0_1" shape="15604.00,100.00 15604.00,93.60 15600.97,92.77 15599.03,91.23 15597.79,90.64 15596.00,90.40 15596.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="b11" type="priority" x="17100.00" y="100.00" incLanes="z11_0 z11_1 z11_2" intLanes=":b11_0_0 :b11_0_1" shape="17104.00,100.00 17104.00,93.60 17100.97,92.77 17099.03,91.23 17097.79,90.64 17096.00,90.40 17096.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="b2" type="priority" x="3600.00" y="100.00" incLanes="z2_0 z2_1 z2_2" intLanes=":b2_0_0 :b2_0_1" shape="3604.00,100.00 3604.00,93.60 3600.97,92.77 3599.03,91.23 3597.79,90.64 3596.00,90.40 3596.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="b3" type="priority" x="5100.00" y="100.00" incLanes="z3_0 z3_1 z3_2" intLanes=":b3_0_0 :b3_0_1" shape="5104.00,100.00 5104.00,93.60 5100.97,92.77 5099.03,91.23 5097.79,90.64 5096.00,90.40 5096.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="b4" type="priority" x="6600.00" y="100.00" incLanes="z4_0 z4_1 z4_2" intLanes=":b4_0_0 :b4_0_1" shape="6604.00,100.00 6604.00,93.60 6600.97,92.77 6599.03,91.23 6597.79,90.64 6596.00,90.40 6596.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="b5" type="priority" x="8100.00" y="100.00" incLanes="z5_0 z5_1 z5_2" intLanes=":b5_0_0 :b5_0_1" shape="8104.00,100.00 8104.00,93.60 8100.97,92.77 8099.03,91.23 8097.79,90.64 8096.00,90.40 8096.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="b6" type="priority" x="9600.00" y="100.00" incLanes="z6_0 z6_1 z6_2" intLanes=":b6_0_0 :b6_0_1" shape="9604.00,100.00 9604.00,93.60 9600.97,92.77 9599.03,91.23 9597.79,90.64 9596.00,90.40 9596.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="b7" type="priority" x="11100.00" y="100.00" incLanes="z7_0 z7_1 z7_2" intLanes=":b7_0_0 :b7_0_1" shape="11104.00,100.00 11104.00,93.60 11100.97,92.77 11099.03,91.23 11097.79,90.64 11096.00,90.40 11096.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="b8" type="priority" x="12600.00" y="100.00" incLanes="z8_0 z8_1 z8_2" intLanes=":b8_0_0 :b8_0_1" shape="12604.00,100.00 12604.00,93.60 12600.97,92.77 12599.03,91.23 12597.79,90.64 12596.00,90.40 12596.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="b9" type="priority" x="14100.00" y="100.00" incLanes="z9_0 z9_1 z9_2" intLanes=":b9_0_0 :b9_0_1" shape="14104.00,100.00 14104.00,93.60 14100.97,92.77 14099.03,91.23 14097.79,90.64 14096.00,90.40 14096.00,100.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="n0" type="dead_end" x="0.00" y="100.00" incLanes="" intLanes="" shape="0.00,100.00 0.00,93.60"/>
    <junction id="r1" type="dead_end" x="1500.00" y="0.00" incLanes="" intLanes="" shape="1500.00,0.00 1501.01,-3.04"/>
    <junction id="r10" type="dead_end" x="15000.00" y="0.00" incLanes="" intLanes="" shape="15000.00,-0.00 15001.01,-3.04"/>
    <junction id="r11" type="dead_end" x="16500.00" y="0.00" incLanes="" intLanes="" shape="16500.00,0.00 16501.01,-3.04"/>
    <junction id="r2" type="dead_end" x="3000.00" y="0.00" incLanes="" intLanes="" shape="3000.00,0.00 3001.01,-3.04"/>
    <junction id="r3" type="dead_end" x="4500.00" y="0.00" incLanes="" intLanes="" shape="4500.00,0.00 4501.01,-3.04"/>
    <junction id="r4" type="dead_end" x="6000.00" y="0.00" incLanes="" intLanes="" shape="6000.00,0.00 6001.01,-3.04"/>
    <junction id="r5" type="dead_end" x="7500.00" y="0.00" incLanes="" intLanes="" shape="7500.00,0.00 7501.01,-3.04"/>
    <junction id="r6" type="dead_end" x="9000.00" y="0.00" incLanes="" intLanes="" shape="9000.00,-0.00 9001.01,-3.04"/>
    <junction id="r7" type="dead_end" x="10500.00" y="0.00" incLanes="" intLanes="" shape="10500.00,-0.00 10501.01,-3.04"/>
    <junction id="r8" type="dead_end" x="12000.00" y="0.00" incLanes="" intLanes="" shape="12000.00,-0.00 12001.01,-3.04"/>
    <junction id="r9" type="dead_end" x="13500.00" y="0.00" incLanes="" intLanes="" shape="13500.00,-0.00 13501.01,-3.04"/>

    <connection from="m0" to="z1" fromLane="0" toLane="1" via=":a1_1_0" dir="s" state="M"/>
    <connection from="m0" to="z1" fromLane="1" toLane="2" via=":a1_1_1" dir="s" state="M"/>
    <connection from="m1" to="z2" fromLane="0" toLane="1" via=":a2_1_0" dir="s" state="M"/>
    <connection from="m1" to="z2" fromLane="1" toLane="2" via=":a2_1_1" dir="s" state="M"/>
    <connection from="m10" to="z11" fromLane="0" toLane="1" via=":a11_1_0" dir="s" state="M"/>
    <connection from="m10" to="z11" fromLane="1" toLane="2" via=":a11_1_1" dir="s" state="M"/>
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
