<?xml version="1.0" encoding="UTF-8"?>
<!-- One edge, two lanes (lane 0 = right, where ego and lead drive; lane 1 = left, where cut-in
     vehicles come from). Speed limit 40 m/s: above every cycle's top speed (US06: 35.9 m/s). -->
<edges xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/edges_file.xsd">
    <edge id="road" from="start" to="end" priority="1" numLanes="2" speed="40.00"/>
</edges>
