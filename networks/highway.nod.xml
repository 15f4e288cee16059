<?xml version="1.0" encoding="UTF-8"?>
<!-- Straight two-lane highway, 20 km: longer than every shipped drive cycle (FTP-75: 17.77 km)
     plus the ego's start and initial gap. Rebuild highway.net.xml with:
     netconvert -c networks/highway.netccfg -->
<nodes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/nodes_file.xsd">
    <node id="start" x="0.0" y="0.0" type="priority"/>
    <node id="end" x="20000.0" y="0.0" type="priority"/>
</nodes>
