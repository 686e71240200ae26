<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-15T00:36:36.373985+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <sumo-net-file value="cutB.net.xml"/>
    </input>

    <output>
        <output-file value="cut3.net.xml"/>
        <output.street-names value="true"/>
    </output>

    <processing>
        <geometry.min-radius.fix.railways value="false"/>
        <geometry.avoid-overlap value="false"/>
        <geometry.max-grade.fix value="false"/>
        <offset.disable-normalization value="true"/>
    </processing>

    <edge_removal>
        <keep-edges.input-file value="keep.txt"/>
    </edge_removal>

    <junctions>
        <no-internal-links value="true"/>
        <no-turnarounds value="true"/>
        <junctions.corner-detail value="0"/>
    </junctions>

    <pedestrian>
        <walkingareas value="1"/>
    </pedestrian>

</netconvertConfiguration>
-->

<net version="1.20" walkingareas="true" limitTurnSpeed="5.50" avoidOverlap="0" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="-398790.46,-5809246.45" convBoundary="938.86,421.82,1800.23,1202.14" origBoundary="13.453860,52.424406,13.575739,52.459757" projParameter="+proj=utm +zone=33 +ellps=WGS84 +datum=WGS84 +units=m +no_defs"/>

    <type id="highway.living_street" priority="3" numLanes="1" speed="2.78" disallow="tram rail_urban rail rail_electric ship" oneway="0"/>
    <type id="highway.residential" priority="4" numLanes="1" speed="13.89" disallow="pedestrian tram rail_urban rail rail_electric ship" oneway="0" sidewalkWidth="2.00"/>
    <type id="highway.secondary" priority="7" numLanes="2" speed="13.89" disallow="pedestrian tram rail_urban rail rail_electric ship" oneway="0" sidewalkWidth="3.00"/>
    <type id="highway.unclassified" priority="5" numLanes="1" speed="13.89" disallow="pedestrian tram rail_urban rail rail_electric ship" oneway="0" sidewalkWidth="2.00"/>

    <edge id="-142575655#1" from="cluster_2648427259_2648427260_3180391891_3180391894_38919786" to="4566425157" name="Abram-Joffe-Straße" priority="5" type="highway.unclassified" shape="1308.83,1079.85 1342.78,1111.04">
        <lane id="-142575655#1_0" index="0" allow="pedestrian" speed="13.89" length="53.87" width="2.00" shape="1311.80,1076.88 1345.62,1107.95">
        </lane>
        <lane id="-142575655#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="53.87" shape="1310.04,1078.79 1343.86,1109.86">
        </lane>
    </edge>
    <edge id="-142575655#10" from="cluster_1789928382_664166124_664166125_664166127" to="4004564033" name="Abram-Joffe-Straße" priority="5" type="highway.unclassified" shape="1079.64,873.34 1084.26,876.97 1120.18,908.61">
        <lane id="-142575655#10_0" index="0" allow="pedestrian" speed="13.89" length="59.58" width="2.00" shape="1086.76,873.59 1086.95,873.74 1122.84,905.36">
        </lane>
        <lane id="-142575655#10_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="59.58" shape="1085.16,875.64 1085.28,875.74 1121.13,907.31">
        </lane>
    </edge>
    <edge id="-142575655#4" from="833046588" to="cluster_2648427259_2648427260_3180391891_3180391894_38919786" name="Abram-Joffe-Straße" priority="5" type="highway.unclassified" shape="1249.00,1024.90 1298.60,1070.45">
        <lane id="-142575655#4_0" index="0" allow="pedestrian" speed="13.89" length="75.17" width="2.00" shape="1251.95,1021.91 1301.19,1067.13">
        </lane>
        <lane id="-142575655#4_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="75.17" shape="1250.19,1023.82 1299.44,1069.04">
        </lane>
    </edge>
    <edge id="-142575655#5" from="833045584" to="833046588" name="Abram-Joffe-Straße" priority="5" type="highway.unclassified">
        <lane id="-142575655#5_0" index="0" allow="pedestrian" speed="13.89" length="26.04" width="2.00" shape="1232.72,1004.33 1251.72,1021.70">
        </lane>
        <lane id="-142575655#5_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="26.04" shape="1230.97,1006.25 1249.97,1023.62">
        </lane>
    </edge>
    <edge id="-142575655#6" from="664166211" to="833045584" name="Abram-Joffe-Straße" priority="5" type="highway.unclassified" shape="1206.57,986.37 1211.07,990.42 1213.42,992.54 1229.78,1007.33">
        <lane id="-142575655#6_0" index="0" allow="pedestrian" speed="13.89" length="31.27" width="2.00" shape="1214.89,988.21 1216.24,989.42 1232.49,1004.11">
        </lane>
        <lane id="-142575655#6_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="31.27" shape="1213.15,990.15 1214.49,991.35 1230.74,1006.04">
        </lane>
    </edge>
    <edge id="-142575655#7" from="5950267527" to="664166211" name="Abram-Joffe-Straße" priority="5" type="highway.unclassified" shape="1144.83,930.38 1161.51,945.55 1199.75,980.31 1206.57,986.37">
        <lane id="-142575655#7_0" index="0" allow="pedestrian" speed="13.89" length="83.35" width="2.00" shape="1147.77,927.37 1164.34,942.44 1202.56,977.19 1204.02,978.49">
        </lane>
        <lane id="-142575655#7_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="83.35" shape="1146.02,929.30 1162.59,944.37 1200.82,979.12 1202.30,980.43">
        </lane>
    </edge>
    <edge id="-142575655#8" from="664166202" to="5950267527" name="Abram-Joffe-Straße" priority="5" type="highway.unclassified">
        <lane id="-142575655#8_0" index="0" allow="pedestrian" speed="13.89" length="5.40" width="2.00" shape="1143.76,923.74 1147.54,927.17">
        </lane>
        <lane id="-142575655#8_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="5.40" shape="1142.01,925.66 1145.79,929.09">
        </lane>
    </edge>
    <edge id="-142575655#9" from="4004564033" to="664166202" name="Abram-Joffe-Straße" priority="5" type="highway.unclassified">
        <lane id="-142575655#9_0" index="0" allow="pedestrian" speed="13.89" length="27.49" width="2.00" shape="1123.06,905.55 1143.49,923.50">
        </lane>
        <lane id="-142575655#9_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="27.49" shape="1121.35,907.51 1141.78,925.45">
        </lane>
    </edge>
    <edge id="-142575656#10" from="1560224022" to="283720461" name="Albert-Einstein-Straße" priority="5" type="highway.unclassified">
        <lane id="-142575656#10_0" index="0" allow="pedestrian" speed="13.89" length="25.66" width="2.00" shape="1564.22,600.74 1578.06,612.84">
        </lane>
        <lane id="-142575656#10_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="25.66" shape="1562.51,602.70 1576.35,614.80">
        </lane>
    </edge>
    <edge id="-142575656#11" from="1568241535" to="1560224022" name="Albert-Einstein-Straße" priority="5" type="highway.unclassified">
        <lane id="-142575656#11_0" index="0" allow="pedestrian" speed="13.89" length="33.58" width="2.00" shape="1533.81,573.85 1553.46,591.27">
        </lane>
        <lane id="-142575656#11_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="33.58" shape="1532.09,575.80 1551.74,593.22">
        </lane>
    </edge>
    <edge id="-142575656#12" from="cluster_1560223947_2399724246" to="1568241535" name="Albert-Einstein-Straße" priority="5" type="highway.unclassified" shape="1512.26,561.28 1530.93,576.91">
        <lane id="-142575656#12_0" index="0" allow="pedestrian" speed="13.89" length="26.46" width="2.00" shape="1520.52,562.71 1533.53,573.61">
        </lane>
        <lane id="-142575656#12_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="26.46" shape="1518.85,564.71 1531.86,575.60">
        </lane>
    </edge>
    <edge id="-142575656#14" from="1560223884" to="cluster_1560223947_2399724246" name="Albert-Einstein-Straße" priority="5" type="highway.unclassified" shape="1476.29,530.66 1509.04,558.54">
        <lane id="-142575656#14_0" index="0" allow="pedestrian" speed="13.89" length="45.12" width="2.00" shape="1479.12,527.56 1509.51,553.42">
        </lane>
        <lane id="-142575656#14_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="45.12" shape="1477.44,529.54 1507.82,555.40">
        </lane>
    </edge>
    <edge id="-142575656#15" from="cluster_1292264930_1311765040_1610131638_350553969_5546255285_5546255410" to="1560223884" name="Albert-Einstein-Straße" priority="5" type="highway.unclassified" shape="1442.44,502.70 1449.34,508.40 1476.29,530.66">
        <lane id="-142575656#15_0" index="0" allow="pedestrian" speed="13.89" length="50.95" width="2.00" shape="1450.67,504.05 1452.01,505.16 1478.85,527.33">
        </lane>
        <lane id="-142575656#15_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="50.95" shape="1449.01,506.06 1450.36,507.17 1477.20,529.33">
        </lane>
    </edge>
    <edge id="-142575656#5" from="1451168462" to="cluster_1560224280_499495781" name="Albert-Einstein-Straße" priority="5" type="highway.unclassified" shape="1698.11,723.95 1713.58,738.98">
        <lane id="-142575656#5_0" index="0" allow="pedestrian" speed="13.89" length="24.69" width="2.00" shape="1701.14,721.04 1718.74,738.14">
        </lane>
        <lane id="-142575656#5_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="24.69" shape="1699.33,722.91 1716.93,740.01">
        </lane>
    </edge>
    <edge id="-142575656#6" from="1560224207" to="1451168462" name="Albert-Einstein-Straße" priority="5" type="highway.unclassified">
        <lane id="-142575656#6_0" index="0" allow="pedestrian" speed="13.89" length="59.86" width="2.00" shape="1663.43,684.43 1700.93,720.83">
        </lane>
        <lane id="-142575656#6_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="59.86" shape="1661.62,686.30 1699.12,722.70">
        </lane>
    </edge>
    <edge id="-142575656#7" from="283719736" to="1560224207" name="Albert-Einstein-Straße" priority="5" type="highway.unclassified">
        <lane id="-142575656#7_0" index="0" allow="pedestrian" speed="13.89" length="65.27" width="2.00" shape="1607.49,637.66 1652.12,674.32">
        </lane>
        <lane id="-142575656#7_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="65.27" shape="1605.84,639.67 1650.47,676.33">
        </lane>
    </edge>
    <edge id="-142575656#8" from="1568241573" to="283719736" name="Albert-Einstein-Straße" priority="5" type="highway.unclassified">
        <lane id="-142575656#8_0" index="0" allow="pedestrian" speed="13.89" length="27.33" width="2.00" shape="1586.80,619.93 1607.35,637.54">
        </lane>
        <lane id="-142575656#8_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="27.33" shape="1585.11,621.90 1605.66,639.51">
        </lane>
    </edge>
    <edge id="-142575656#9" from="283720461" to="1568241573" name="Albert-Einstein-Straße" priority="5" type="highway.unclassified">
        <lane id="-142575656#9_0" index="0" allow="pedestrian" speed="13.89" length="11.05" width="2.00" shape="1578.11,612.89 1586.51,619.68">
        </lane>
        <lane id="-142575656#9_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="11.05" shape="1576.48,614.91 1584.88,621.70">
        </lane>
    </edge>
    <edge id="-142575659#0" from="1472997321" to="38919841" name="Carl-Scheele-Straße" priority="5" type="highway.unclassified">
        <lane id="-142575659#0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="37.80" shape="1023.02,665.26 1056.49,681.68">
        </lane>
    </edge>
    <edge id="-142575659#1" from="38919854" to="1472997321" name="Carl-Scheele-Straße" priority="5" type="highway.unclassified">
        <lane id="-142575659#1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="92.83" shape="939.57,624.27 1022.89,665.19">
        </lane>
    </edge>
    <edge id="-142575674#0" from="283721348" to="1560224022" name="Gottfried-Leibniz-Straße" priority="5" type="highway.unclassified">
        <lane id="-142575674#0_0" index="0" allow="pedestrian" speed="13.89" length="7.83" width="2.00" shape="1547.82,602.15 1548.15,601.79">
        </lane>
        <lane id="-142575674#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="7.83" shape="1549.77,603.88 1550.09,603.52">
        </lane>
    </edge>
    <edge id="-142575674#1" from="5750123851" to="283721348" name="Gottfried-Leibniz-Straße" priority="5" type="highway.unclassified">
        <lane id="-142575674#1_0" index="0" allow="pedestrian" speed="13.89" length="59.13" width="2.00" shape="1508.88,646.68 1547.61,602.40">
        </lane>
        <lane id="-142575674#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="59.13" shape="1510.83,648.39 1549.57,604.11">
        </lane>
    </edge>
    <edge id="-142575674#2" from="1560224186" to="5750123851" name="Gottfried-Leibniz-Straße" priority="5" type="highway.unclassified">
        <lane id="-142575674#2_0" index="0" allow="pedestrian" speed="13.89" length="29.41" width="2.00" shape="1494.20,663.45 1508.68,646.91">
        </lane>
        <lane id="-142575674#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="29.41" shape="1496.15,665.17 1510.64,648.62">
        </lane>
    </edge>
    <edge id="-142575674#5" from="cluster_1704693650_1866350919_38920778_671564358" to="1560224186" name="Gottfried-Leibniz-Straße" priority="5" type="highway.unclassified" shape="1456.46,714.40 1461.96,707.89 1463.68,705.87 1492.57,671.69">
        <lane id="-142575674#5_0" index="0" allow="pedestrian" speed="13.89" length="64.34" width="2.00" shape="1458.86,705.05 1460.48,703.15 1484.82,674.36">
        </lane>
        <lane id="-142575674#5_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="64.34" shape="1460.85,706.73 1462.46,704.83 1486.80,676.04">
        </lane>
    </edge>
    <edge id="-142575677#2" from="270931592" to="345618782" name="Hans-Schmidt-Straße" priority="4" type="highway.residential" shape="1516.24,1077.24 1583.43,1138.90 1608.09,1161.39 1651.11,1199.99 1653.26,1202.14">
        <lane id="-142575677#2_0" index="0" allow="pedestrian" speed="13.89" length="185.41" width="2.00" shape="1519.19,1074.25 1586.26,1135.80 1610.91,1158.28 1654.00,1196.94 1656.23,1199.17">
        </lane>
        <lane id="-142575677#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="185.41" shape="1517.43,1076.16 1584.51,1137.72 1609.16,1160.20 1652.21,1198.83 1654.39,1201.01">
        </lane>
    </edge>
    <edge id="-142575677#3" from="38918537" to="270931592" name="Hans-Schmidt-Straße" priority="4" type="highway.residential">
        <lane id="-142575677#3_0" index="0" allow="pedestrian" speed="13.89" length="50.58" width="2.00" shape="1487.62,1045.07 1518.98,1074.05">
        </lane>
        <lane id="-142575677#3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="50.58" shape="1485.86,1046.98 1517.22,1075.96">
        </lane>
    </edge>
    <edge id="-142575687#0" from="671564381" to="cluster_1560225008_671564380" name="Katharina-Boll-Dornberger-Straße" priority="5" type="highway.unclassified" shape="1332.35,1042.60 1398.36,969.86">
        <lane id="-142575687#0_0" index="0" allow="pedestrian" speed="13.89" length="101.88" width="2.00" shape="1329.34,1039.67 1390.27,972.52">
        </lane>
        <lane id="-142575687#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="101.88" shape="1331.26,1041.42 1392.20,974.27">
        </lane>
    </edge>
    <edge id="-142575687#1" from="cluster_2648427259_2648427260_3180391891_3180391894_38919786" to="671564381" name="Katharina-Boll-Dornberger-Straße" priority="5" type="highway.unclassified" shape="1303.79,1075.22 1308.79,1069.38 1332.35,1042.60">
        <lane id="-142575687#1_0" index="0" allow="pedestrian" speed="13.89" length="46.95" width="2.00" shape="1305.40,1066.88 1305.62,1066.63 1329.10,1039.93">
        </lane>
        <lane id="-142575687#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="46.95" shape="1307.38,1068.57 1307.58,1068.33 1331.05,1041.65">
        </lane>
    </edge>
    <edge id="-142575688#0" from="294829881" to="1560224186" name="Kekuléstraße" priority="5" type="highway.unclassified">
        <lane id="-142575688#0_0" index="0" allow="pedestrian" speed="13.89" length="55.22" width="2.00" shape="1454.42,631.73 1489.97,663.71">
        </lane>
        <lane id="-142575688#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="55.22" shape="1452.68,633.66 1488.23,665.64">
        </lane>
    </edge>
    <edge id="-142575688#1" from="1560224026" to="294829881" name="Kekuléstraße" priority="5" type="highway.unclassified">
        <lane id="-142575688#1_0" index="0" allow="pedestrian" speed="13.89" length="49.22" width="2.00" shape="1416.89,599.74 1454.13,631.48">
        </lane>
        <lane id="-142575688#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="49.22" shape="1415.20,601.72 1452.45,633.46">
        </lane>
    </edge>
    <edge id="-142575688#2" from="2531797968" to="1560224026" name="Kekuléstraße" priority="5" type="highway.unclassified">
        <lane id="-142575688#2_0" index="0" allow="pedestrian" speed="13.89" length="11.01" width="2.00" shape="1408.47,592.62 1416.65,599.54">
        </lane>
        <lane id="-142575688#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="11.01" shape="1406.79,594.60 1414.97,601.52">
        </lane>
    </edge>
    <edge id="-142575688#3" from="1560223979" to="2531797968" name="Kekuléstraße" priority="5" type="highway.unclassified" shape="1380.48,574.48 1386.94,579.94 1405.64,595.73">
        <lane id="-142575688#3_0" index="0" allow="pedestrian" speed="13.89" length="32.93" width="2.00" shape="1388.73,575.96 1389.65,576.73 1408.24,592.42">
        </lane>
        <lane id="-142575688#3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="32.93" shape="1387.05,577.94 1387.97,578.72 1406.56,594.41">
        </lane>
    </edge>
    <edge id="-142575688#4" from="1293775053" to="1560223979" name="Kekuléstraße" priority="5" type="highway.unclassified" shape="1346.55,545.27 1372.78,567.74 1380.48,574.48">
        <lane id="-142575688#4_0" index="0" allow="pedestrian" speed="13.89" length="44.77" width="2.00" shape="1349.40,542.18 1375.53,564.56 1377.80,566.55">
        </lane>
        <lane id="-142575688#4_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="44.77" shape="1347.70,544.15 1373.83,566.53 1376.09,568.51">
        </lane>
    </edge>
    <edge id="-142575688#5" from="1293775041" to="1293775053" name="Kekuléstraße" priority="5" type="highway.unclassified">
        <lane id="-142575688#5_0" index="0" allow="pedestrian" speed="13.89" length="33.73" width="2.00" shape="1323.88,520.14 1349.18,541.99">
        </lane>
        <lane id="-142575688#5_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="33.73" shape="1322.18,522.11 1347.48,543.96">
        </lane>
    </edge>
    <edge id="-142575688#6" from="1293775016" to="1293775041" name="Kekuléstraße" priority="5" type="highway.unclassified">
        <lane id="-142575688#6_0" index="0" allow="pedestrian" speed="13.89" length="31.56" width="2.00" shape="1299.74,499.70 1323.62,519.92">
        </lane>
        <lane id="-142575688#6_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="31.56" shape="1298.06,501.69 1321.94,521.90">
        </lane>
    </edge>
    <edge id="-142575688#7" from="1292264947" to="1293775016" name="Kekuléstraße" priority="5" type="highway.unclassified">
        <lane id="-142575688#7_0" index="0" allow="pedestrian" speed="13.89" length="12.48" width="2.00" shape="1290.58,491.30 1299.68,499.65">
        </lane>
        <lane id="-142575688#7_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="12.48" shape="1288.82,493.21 1297.92,501.57">
        </lane>
    </edge>
    <edge id="-142575689" from="38919594" to="1560224485" name="Kroneckerstraße" priority="5" type="highway.unclassified" shape="1265.83,769.39 1271.70,774.97 1314.05,814.06 1319.45,819.02 1340.53,839.67">
        <lane id="-142575689_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="99.63" shape="1272.03,773.07 1272.79,773.80 1315.13,812.88 1320.55,817.86 1336.44,833.42">
        </lane>
    </edge>
    <edge id="-142575690#5" from="1568241558" to="cluster_1568241533_283018932_607638014" name="Ludwig-Boltzmann-Straße" priority="5" type="highway.unclassified" shape="1008.51,602.63 973.34,594.65">
        <lane id="-142575690#5_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="40.09" shape="1008.02,604.16 971.34,595.84">
        </lane>
    </edge>
    <edge id="-142575690#6" from="283018933" to="1568241558" name="Ludwig-Boltzmann-Straße" priority="5" type="highway.unclassified" shape="1092.43,627.76 1056.29,613.88 1008.51,602.63">
        <lane id="-142575690#6_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="87.80" shape="1091.72,629.20 1055.82,615.41 1008.28,604.22">
        </lane>
    </edge>
    <edge id="-142575690#7" from="1370020156" to="283018933" name="Ludwig-Boltzmann-Straße" priority="5" type="highway.unclassified">
        <lane id="-142575690#7_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="63.52" shape="1151.04,651.91 1092.00,629.31">
        </lane>
    </edge>
    <edge id="-142575690#8" from="1560224141" to="1370020156" name="Ludwig-Boltzmann-Straße" priority="5" type="highway.unclassified">
        <lane id="-142575690#8_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="24.52" shape="1168.52,658.37 1151.34,652.02">
        </lane>
    </edge>
    <edge id="-142575691#0" from="4931609738" to="1560224076" name="Magnusstraße" priority="5" type="highway.unclassified" shape="1349.12,611.75 1337.01,625.52 1329.15,634.47">
        <lane id="-142575691#0_0" index="0" allow="pedestrian" speed="13.89" length="30.25" width="2.00" shape="1352.18,614.63 1340.16,628.29 1337.69,631.11">
        </lane>
        <lane id="-142575691#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="30.25" shape="1350.23,612.91 1338.21,626.58 1335.74,629.39">
        </lane>
    </edge>
    <edge id="-142575691#1" from="1560223979" to="4931609738" name="Magnusstraße" priority="5" type="highway.unclassified" shape="1380.48,574.48 1377.12,578.48 1349.12,611.75">
        <lane id="-142575691#1_0" index="0" allow="pedestrian" speed="13.89" length="48.71" width="2.00" shape="1379.05,582.71 1352.42,614.35">
        </lane>
        <lane id="-142575691#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="48.71" shape="1377.06,581.03 1350.43,612.67">
        </lane>
    </edge>
    <edge id="-142575691#2" from="cluster_1292264930_1311765040_1610131638_350553969_5546255285_5546255410" to="1560223979" name="Magnusstraße" priority="5" type="highway.unclassified" shape="1423.69,524.32 1385.97,568.12 1380.48,574.48">
        <lane id="-142575691#2_0" index="0" allow="pedestrian" speed="13.89" length="85.10" width="2.00" shape="1426.87,527.06 1389.15,570.86 1388.40,571.73">
        </lane>
        <lane id="-142575691#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="85.10" shape="1424.90,525.36 1387.18,569.16 1386.43,570.03">
        </lane>
    </edge>
    <edge id="-142575701#0" from="cluster_5383645778_702256928" to="cluster_1560225011_38918531" name="Rumplerzeile" priority="3" type="highway.living_street" shape="1526.31,946.29 1547.93,966.59">
        <lane id="-142575701#0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="2.78" length="30.57" shape="1527.41,945.12 1543.42,960.16">
        </lane>
    </edge>
    <edge id="-142575701#2" from="1560224850" to="cluster_5383645778_702256928" name="Rumplerzeile" priority="3" type="highway.living_street" shape="1509.11,930.26 1525.37,945.41">
        <lane id="-142575701#2_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="2.78" length="22.87" shape="1510.31,929.19 1526.46,944.24">
        </lane>
    </edge>
    <edge id="-142575701#3" from="671564384" to="1560224850" name="Rumplerzeile" priority="3" type="highway.living_street">
        <lane id="-142575701#3_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="2.78" length="69.78" shape="1463.77,887.14 1510.08,928.98">
        </lane>
    </edge>
    <edge id="-142575704#0" from="5059158624" to="1560224383" name="Volmerstraße" priority="5" type="highway.unclassified">
        <lane id="-142575704#0_0" index="0" allow="pedestrian" speed="13.89" length="83.69" width="2.00" shape="1613.34,736.02 1563.23,792.84">
        </lane>
        <lane id="-142575704#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="83.69" shape="1611.39,734.30 1561.28,791.12">
        </lane>
    </edge>
    <edge id="-142575704#1" from="1560224207" to="5059158624" name="Volmerstraße" priority="5" type="highway.unclassified">
        <lane id="-142575704#1_0" index="0" allow="pedestrian" speed="13.89" length="67.99" width="2.00" shape="1653.38,690.62 1613.34,736.02">
        </lane>
        <lane id="-142575704#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="67.99" shape="1651.43,688.90 1611.39,734.30">
        </lane>
    </edge>
    <edge id="-142575704#2" from="5579116840" to="1560224207" name="Volmerstraße" priority="5" type="highway.unclassified">
        <lane id="-142575704#2_0" index="0" allow="pedestrian" speed="13.89" length="79.08" width="2.00" shape="1709.46,624.60 1662.97,679.53">
        </lane>
        <lane id="-142575704#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="79.08" shape="1707.47,622.92 1660.98,677.85">
        </lane>
    </edge>
    <edge id="-142575710#0" from="cluster_1560225008_671564380" to="cluster_1560224635_270506136" name="Zum Großen Windkanal" priority="4" type="highway.residential" shape="1385.88,958.85 1300.65,881.92">
        <lane id="-142575710#0_0" index="0" allow="pedestrian" speed="13.89" length="124.31" width="2.00" shape="1377.81,957.23 1303.18,889.86">
        </lane>
        <lane id="-142575710#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="124.31" shape="1379.56,955.30 1304.92,887.93">
        </lane>
    </edge>
    <edge id="-142575710#2" from="5383645779" to="cluster_1560225008_671564380" name="Zum Großen Windkanal" priority="4" type="highway.residential" shape="1413.82,983.69 1398.36,969.86">
        <lane id="-142575710#2_0" index="0" allow="pedestrian" speed="13.89" length="29.06" width="2.00" shape="1410.91,986.72 1400.90,977.77">
        </lane>
        <lane id="-142575710#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="29.06" shape="1412.64,984.78 1402.63,975.83">
        </lane>
    </edge>
    <edge id="-142575710#3" from="581795665" to="5383645779" name="Zum Großen Windkanal" priority="4" type="highway.residential">
        <lane id="-142575710#3_0" index="0" allow="pedestrian" speed="13.89" length="31.23" width="2.00" shape="1434.17,1007.56 1411.13,986.92">
        </lane>
        <lane id="-142575710#3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="31.23" shape="1435.90,1005.62 1412.86,984.98">
        </lane>
    </edge>
    <edge id="-142575710#4" from="5383645783" to="581795665" name="Zum Großen Windkanal" priority="4" type="highway.residential">
        <lane id="-142575710#4_0" index="0" allow="pedestrian" speed="13.89" length="19.54" width="2.00" shape="1448.57,1020.70 1434.36,1007.73">
        </lane>
        <lane id="-142575710#4_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="19.54" shape="1450.32,1018.78 1436.11,1005.81">
        </lane>
    </edge>
    <edge id="-142575710#5" from="38918537" to="5383645783" name="Zum Großen Windkanal" priority="4" type="highway.residential">
        <lane id="-142575710#5_0" index="0" allow="pedestrian" speed="13.89" length="37.37" width="2.00" shape="1470.41,1040.66 1448.79,1020.90">
        </lane>
        <lane id="-142575710#5_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="37.37" shape="1472.16,1038.74 1450.54,1018.98">
        </lane>
    </edge>
    <edge id="-143308493#0" from="5383645781" to="cluster_1560225008_671564380" name="Erich-Thilo-Straße" priority="4" type="highway.residential" shape="1441.69,899.96 1385.88,958.85">
        <lane id="-143308493#0_0" index="0" allow="pedestrian" speed="13.89" length="84.65" width="2.00" shape="1444.64,902.96 1394.06,956.32">
        </lane>
        <lane id="-143308493#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="84.65" shape="1442.75,901.17 1392.18,954.53">
        </lane>
    </edge>
    <edge id="-143308493#1" from="671564384" to="5383645781" name="Erich-Thilo-Straße" priority="4" type="highway.residential">
        <lane id="-143308493#1_0" index="0" allow="pedestrian" speed="13.89" length="22.72" width="2.00" shape="1456.88,890.05 1444.84,902.74">
        </lane>
        <lane id="-143308493#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="22.72" shape="1455.00,888.26 1442.95,900.95">
        </lane>
    </edge>
    <edge id="-143308493#2" from="702256926" to="671564384" name="Erich-Thilo-Straße" priority="4" type="highway.residential">
        <lane id="-143308493#2_0" index="0" allow="pedestrian" speed="13.89" length="75.91" width="2.00" shape="1511.83,830.66 1463.98,882.47">
        </lane>
        <lane id="-143308493#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="75.91" shape="1509.92,828.89 1462.07,880.70">
        </lane>
    </edge>
    <edge id="-143308493#3" from="671564363" to="702256926" name="Erich-Thilo-Straße" priority="4" type="highway.residential">
        <lane id="-143308493#3_0" index="0" allow="pedestrian" speed="13.89" length="34.55" width="2.00" shape="1530.57,811.42 1511.93,830.55">
        </lane>
        <lane id="-143308493#3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="34.55" shape="1528.71,809.61 1510.07,828.73">
        </lane>
    </edge>
    <edge id="-143308505#0" from="1568241433" to="cluster_1560223947_2399724246" name="Gustav-Kirchhoff-Straße" priority="5" type="highway.unclassified" shape="1538.93,530.05 1512.26,561.28">
        <lane id="-143308505#0_0" index="0" allow="pedestrian" speed="13.89" length="41.37" width="2.00" shape="1542.03,532.89 1520.16,558.49">
        </lane>
        <lane id="-143308505#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="41.37" shape="1540.05,531.20 1518.19,556.80">
        </lane>
    </edge>
    <edge id="-143308505#1" from="5579116901" to="1568241433" name="Gustav-Kirchhoff-Straße" priority="5" type="highway.unclassified">
        <lane id="-143308505#1_0" index="0" allow="pedestrian" speed="13.89" length="17.24" width="2.00" shape="1553.31,519.65 1542.22,532.66">
        </lane>
        <lane id="-143308505#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="17.24" shape="1551.33,517.97 1540.25,530.97">
        </lane>
    </edge>
    <edge id="-143308505#2" from="1568241390" to="5579116901" name="Gustav-Kirchhoff-Straße" priority="5" type="highway.unclassified">
        <lane id="-143308505#2_0" index="0" allow="pedestrian" speed="13.89" length="26.00" width="2.00" shape="1570.17,499.86 1553.31,519.65">
        </lane>
        <lane id="-143308505#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="26.00" shape="1568.19,498.18 1551.33,517.97">
        </lane>
    </edge>
    <edge id="-143308521#6" from="1560224444" to="2127600832" name="Johann-Hittorf-Straße" priority="5" type="highway.unclassified">
        <lane id="-143308521#6_0" index="0" allow="pedestrian" speed="13.89" length="10.94" width="2.00" shape="1000.05,837.10 990.40,832.25">
        </lane>
        <lane id="-143308521#6_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="10.94" shape="1001.21,834.77 991.56,829.93">
        </lane>
    </edge>
    <edge id="-143308521#7" from="1682009714" to="1560224444" name="Johann-Hittorf-Straße" priority="5" type="highway.unclassified">
        <lane id="-143308521#7_0" index="0" allow="pedestrian" speed="13.89" length="43.58" width="2.00" shape="1039.28,856.18 1000.35,837.25">
        </lane>
        <lane id="-143308521#7_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="43.58" shape="1040.42,853.84 1001.49,834.91">
        </lane>
    </edge>
    <edge id="-143308521#8" from="cluster_1789928382_664166124_664166125_664166127" to="1682009714" name="Johann-Hittorf-Straße" priority="5" type="highway.unclassified" shape="1070.21,866.52 1061.14,862.22 1041.25,852.47">
        <lane id="-143308521#8_0" index="0" allow="pedestrian" speed="13.89" length="37.95" width="2.00" shape="1062.55,867.54 1059.32,866.00 1039.54,856.31">
        </lane>
        <lane id="-143308521#8_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="37.95" shape="1063.66,865.19 1060.45,863.66 1040.68,853.97">
        </lane>
    </edge>
    <edge id="-143308527#0" from="4467680973" to="cluster_1560225011_38918531" name="Merlitzstraße" priority="5" type="highway.unclassified" shape="1571.07,982.40 1550.72,963.62">
        <lane id="-143308527#0_0" index="0" allow="pedestrian" speed="13.89" length="27.97" width="2.00" shape="1568.11,985.38 1553.50,971.91">
        </lane>
        <lane id="-143308527#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="27.97" shape="1569.87,983.47 1555.27,969.99">
        </lane>
    </edge>
    <edge id="-143308527#1" from="287944371" to="4467680973" name="Merlitzstraße" priority="5" type="highway.unclassified">
        <lane id="-143308527#1_0" index="0" allow="pedestrian" speed="13.89" length="24.38" width="2.00" shape="1586.03,1001.94 1568.33,985.59">
        </lane>
        <lane id="-143308527#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="24.38" shape="1587.80,1000.03 1570.09,983.68">
        </lane>
    </edge>
    <edge id="-143308527#2" from="4467680971" to="287944371" name="Merlitzstraße" priority="5" type="highway.unclassified">
        <lane id="-143308527#2_0" index="0" allow="pedestrian" speed="13.89" length="14.09" width="2.00" shape="1596.71,1011.27 1586.32,1002.19">
        </lane>
        <lane id="-143308527#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="14.09" shape="1598.42,1009.32 1588.03,1000.23">
        </lane>
    </edge>
    <edge id="-143308527#3" from="cluster_1371616222_1568241856" to="4467680971" name="Merlitzstraße" priority="5" type="highway.unclassified" shape="1604.50,1012.48 1599.59,1008.21">
        <lane id="-143308527#3_0" index="0" allow="pedestrian" speed="13.89" length="9.06" width="2.00" shape="1601.74,1015.65 1596.95,1011.48">
        </lane>
        <lane id="-143308527#3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="9.06" shape="1603.45,1013.69 1598.65,1009.52">
        </lane>
    </edge>
    <edge id="-143308527#5" from="5379032869" to="cluster_1371616222_1568241856" name="Merlitzstraße" priority="5" type="highway.unclassified" shape="1631.79,1036.67 1608.26,1015.94">
        <lane id="-143308527#5_0" index="0" allow="pedestrian" speed="13.89" length="33.91" width="2.00" shape="1629.01,1039.82 1605.48,1019.09">
        </lane>
        <lane id="-143308527#5_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="33.91" shape="1630.73,1037.87 1607.20,1017.14">
        </lane>
    </edge>
    <edge id="-143308527#6" from="671564408" to="5379032869" name="Merlitzstraße" priority="5" type="highway.unclassified">
        <lane id="-143308527#6_0" index="0" allow="pedestrian" speed="13.89" length="33.87" width="2.00" shape="1654.33,1062.12 1629.01,1039.82">
        </lane>
        <lane id="-143308527#6_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="33.87" shape="1656.05,1060.17 1630.73,1037.87">
        </lane>
    </edge>
    <edge id="-147859765#0" from="1560223783" to="cluster_1292264930_1311765040_1610131638_350553969_5546255285_5546255410" name="Magnusstraße" priority="5" type="highway.unclassified" shape="1461.87,479.61 1448.72,495.49 1445.90,498.52 1442.44,502.70">
        <lane id="-147859765#0_0" index="0" allow="pedestrian" speed="13.89" length="40.35" width="2.00" shape="1465.10,482.29 1451.88,498.26 1450.35,499.90">
        </lane>
        <lane id="-147859765#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="40.35" shape="1463.10,480.63 1449.92,496.55 1448.35,498.24">
        </lane>
    </edge>
    <edge id="-24733698#0" from="1560592828" to="38919594" name="Brook-Taylor-Straße" priority="5" type="highway.unclassified">
        <lane id="-24733698#0_0" index="0" allow="pedestrian" speed="13.89" length="98.14" width="2.00" shape="1330.27,704.53 1272.29,768.52">
        </lane>
        <lane id="-24733698#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="98.14" shape="1328.35,702.78 1270.36,766.77">
        </lane>
    </edge>
    <edge id="-24733698#1" from="671564357" to="1560592828" name="Brook-Taylor-Straße" priority="5" type="highway.unclassified" shape="1353.21,672.34 1349.01,677.09 1347.35,678.96 1331.94,696.43">
        <lane id="-24733698#1_0" index="0" allow="pedestrian" speed="13.89" length="32.14" width="2.00" shape="1350.69,681.53 1350.50,681.74 1339.95,693.69">
        </lane>
        <lane id="-24733698#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="32.14" shape="1348.74,679.80 1348.55,680.02 1338.00,691.97">
        </lane>
    </edge>
    <edge id="-31050360#2" from="3246050922" to="cluster_2697454314_2697454315_3246050920_3246050921_38918157_493585795_567607201_57343487_945141958_945142201" name="Groß-Berliner Damm" priority="7" type="highway.secondary" shape="1577.73,933.41 1610.01,899.81 1613.44,896.24 1620.06,889.35">
        <lane id="-31050360#2_0" index="0" allow="pedestrian" speed="13.89" length="71.08" width="3.00" shape="1574.72,925.14 1604.31,894.34 1607.74,890.77 1608.96,889.50">
        </lane>
        <lane id="-31050360#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="71.08" shape="1576.95,927.29 1606.55,896.48 1609.98,892.91 1611.20,891.65">
        </lane>
        <lane id="-31050360#2_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="71.08" shape="1579.26,929.51 1608.86,898.70 1612.29,895.13 1613.50,893.86">
        </lane>
    </edge>
    <edge id="-318210377#0" from="945142121" to="3246050922" name="Groß-Berliner Damm" priority="7" type="highway.secondary">
        <lane id="-318210377#0_0" index="0" allow="pedestrian" speed="13.89" length="6.05" width="3.00" shape="1570.37,934.91 1571.68,933.34">
        </lane>
        <lane id="-318210377#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="6.05" shape="1572.75,936.89 1574.06,935.32">
        </lane>
    </edge>
    <edge id="-318210378#0" from="cluster_1560225011_38918531" to="945142121" name="Groß-Berliner Damm" priority="7" type="highway.secondary" shape="1550.72,963.62 1557.66,955.97 1570.92,941.19 1573.86,938.06">
        <lane id="-318210378#0_0" index="0" allow="pedestrian" speed="13.89" length="36.52" width="3.00" shape="1551.71,955.54 1554.17,952.82 1567.43,938.04 1570.31,934.98">
        </lane>
        <lane id="-318210378#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="36.52" shape="1554.00,957.62 1556.47,954.90 1569.73,940.12 1572.57,937.10">
        </lane>
    </edge>
    <edge id="-318210378#2" from="5383645786" to="cluster_1560225011_38918531" name="Groß-Berliner Damm" priority="7" type="highway.secondary" shape="1524.12,992.46 1547.93,966.59">
        <lane id="-318210378#2_0" index="0" allow="pedestrian" speed="13.89" length="37.20" width="3.00" shape="1520.76,989.17 1541.33,966.82">
        </lane>
        <lane id="-318210378#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="37.20" shape="1523.04,991.27 1543.61,968.92">
        </lane>
    </edge>
    <edge id="-318210378#3" from="38918537" to="5383645786" name="Groß-Berliner Damm" priority="7" type="highway.secondary" shape="1479.10,1042.91 1493.34,1025.88 1524.12,992.46">
        <lane id="-318210378#3_0" index="0" allow="pedestrian" speed="13.89" length="67.63" width="3.00" shape="1479.97,1034.54 1489.81,1022.78 1520.56,989.39">
        </lane>
        <lane id="-318210378#3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="67.63" shape="1482.35,1036.53 1492.14,1024.82 1522.84,991.49">
        </lane>
    </edge>
    <edge id="-318210378#4" from="671564383" to="38918537" name="Groß-Berliner Damm" priority="7" type="highway.secondary" shape="1412.40,1116.37 1464.20,1059.17 1479.10,1042.91">
        <lane id="-318210378#4_0" index="0" allow="pedestrian" speed="13.89" length="99.22" width="3.00" shape="1408.92,1113.22 1460.73,1056.00 1471.09,1044.69">
        </lane>
        <lane id="-318210378#4_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="99.22" shape="1411.21,1115.30 1463.02,1058.09 1473.38,1046.79">
        </lane>
    </edge>
    <edge id="-448097237" from="1652675104" to="671564408" name="Merlitzstraße" priority="5" type="highway.unclassified" shape="1800.23,1188.27 1663.41,1064.75 1657.21,1059.06">
        <lane id="-448097237_0" index="0" allow="pedestrian" speed="13.89" length="192.74" width="2.00" shape="1797.42,1191.39 1660.59,1067.87 1654.47,1062.25">
        </lane>
        <lane id="-448097237_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="192.74" shape="1799.16,1189.46 1662.34,1065.94 1656.23,1060.33">
        </lane>
    </edge>
    <edge id="-52081075#10" from="5639475545" to="5950267517" name="Newtonstraße" priority="5" type="highway.unclassified">
        <lane id="-52081075#10_0" index="0" allow="pedestrian" speed="13.89" length="10.75" width="2.00" shape="1106.50,1089.80 1113.60,1082.13">
        </lane>
        <lane id="-52081075#10_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="10.75" shape="1108.41,1091.56 1115.50,1083.89">
        </lane>
    </edge>
    <edge id="-52081075#11" from="cluster_38919770_5950267701_736234760" to="5639475545" name="Newtonstraße" priority="5" type="highway.unclassified" shape="1092.45,1111.15 1109.48,1092.76">
        <lane id="-52081075#11_0" index="0" allow="pedestrian" speed="13.89" length="27.29" width="2.00" shape="1091.85,1105.62 1106.30,1090.02">
        </lane>
        <lane id="-52081075#11_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="27.29" shape="1093.76,1107.38 1108.20,1091.78">
        </lane>
    </edge>
    <edge id="-52081075#2" from="1560224389" to="cluster_1704693650_1866350919_38920778_671564358" name="Newtonstraße" priority="5" type="highway.unclassified" shape="1372.62,804.91 1404.99,771.21 1435.83,737.37 1438.53,734.40 1444.79,727.54">
        <lane id="-52081075#2_0" index="0" allow="pedestrian" speed="13.89" length="114.97" width="2.00" shape="1369.69,801.90 1401.92,768.34 1432.73,734.54 1435.43,731.57 1435.70,731.27">
        </lane>
        <lane id="-52081075#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="114.97" shape="1371.56,803.70 1403.82,770.12 1434.65,736.29 1437.35,733.32 1437.63,733.02">
        </lane>
    </edge>
    <edge id="-52081075#3" from="1560224485" to="1560224389" name="Newtonstraße" priority="5" type="highway.unclassified">
        <lane id="-52081075#3_0" index="0" allow="pedestrian" speed="13.89" length="47.31" width="2.00" shape="1341.08,832.89 1369.44,802.16">
        </lane>
        <lane id="-52081075#3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="47.31" shape="1342.99,834.65 1371.35,803.93">
        </lane>
    </edge>
    <edge id="-52081075#4" from="cluster_1560224635_270506136" to="1560224485" name="Newtonstraße" priority="5" type="highway.unclassified" shape="1306.27,875.61 1340.53,839.67">
        <lane id="-52081075#4_0" index="0" allow="pedestrian" speed="13.89" length="53.88" width="2.00" shape="1305.97,869.83 1332.57,841.93">
        </lane>
        <lane id="-52081075#4_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="53.88" shape="1307.86,871.63 1334.45,843.73">
        </lane>
    </edge>
    <edge id="-52081075#6" from="846231357" to="cluster_1560224635_270506136" name="Newtonstraße" priority="5" type="highway.unclassified" shape="1235.35,954.27 1300.65,881.92">
        <lane id="-52081075#6_0" index="0" allow="pedestrian" speed="13.89" length="101.68" width="2.00" shape="1232.33,951.35 1292.71,884.45">
        </lane>
        <lane id="-52081075#6_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="101.68" shape="1234.26,953.09 1294.64,886.19">
        </lane>
    </edge>
    <edge id="-52081075#7" from="664166211" to="846231357" name="Newtonstraße" priority="5" type="highway.unclassified" shape="1206.57,986.37 1211.90,980.92 1235.35,954.27">
        <lane id="-52081075#7_0" index="0" allow="pedestrian" speed="13.89" length="43.12" width="2.00" shape="1208.76,978.13 1232.10,951.61">
        </lane>
        <lane id="-52081075#7_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="43.12" shape="1210.61,979.95 1210.73,979.83 1234.05,953.32">
        </lane>
    </edge>
    <edge id="-52081075#8" from="4566425139" to="664166211" name="Newtonstraße" priority="5" type="highway.unclassified" shape="1155.35,1042.72 1172.93,1023.50 1201.18,992.58 1206.57,986.37">
        <lane id="-52081075#8_0" index="0" allow="pedestrian" speed="13.89" length="76.15" width="2.00" shape="1152.35,1039.77 1169.83,1020.67 1198.04,989.79 1198.62,989.13">
        </lane>
        <lane id="-52081075#8_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="76.15" shape="1154.27,1041.53 1171.75,1022.42 1199.99,991.52 1200.58,990.83">
        </lane>
    </edge>
    <edge id="-52081075#9" from="5950267517" to="4566425139" name="Newtonstraße" priority="5" type="highway.unclassified" shape="1116.78,1084.87 1122.40,1078.80 1146.46,1052.46 1155.35,1042.72">
        <lane id="-52081075#9_0" index="0" allow="pedestrian" speed="13.89" length="57.13" width="2.00" shape="1113.80,1081.91 1119.31,1075.96 1143.36,1049.63 1152.15,1040.00">
        </lane>
        <lane id="-52081075#9_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="57.13" shape="1115.71,1083.67 1121.22,1077.72 1145.28,1051.38 1154.07,1041.75">
        </lane>
    </edge>
    <edge id="-71028774#0" from="1560224201" to="cluster_1560224191_1560224195_2697454310_443598395" name="Carl-Scheele-Straße" priority="5" type="highway.unclassified" shape="1077.13,685.79 1162.75,683.22">
        <lane id="-71028774#0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="91.05" shape="1077.21,684.19 1153.86,681.89">
        </lane>
    </edge>
    <edge id="-71028774#1" from="38919841" to="1560224201" name="Carl-Scheele-Straße" priority="5" type="highway.unclassified" shape="1056.12,683.28 1067.34,685.87 1077.13,685.79">
        <lane id="-71028774#1_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="21.31" shape="1056.84,681.80 1067.52,684.27 1076.99,684.19">
        </lane>
    </edge>
    <edge id="-71028777#0" from="cluster_3351106797_5383669310" to="1560592828" name="Carl-Scheele-Straße" priority="5" type="highway.unclassified" shape="1283.38,680.48 1310.83,679.82 1316.45,681.94 1327.48,692.26 1331.94,696.43">
        <lane id="-71028777#0_0" index="0" allow="pedestrian" speed="13.89" length="57.00" width="2.00" shape="1283.28,676.28 1311.55,675.60 1318.71,678.30 1329.44,688.34">
        </lane>
        <lane id="-71028777#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="57.00" shape="1283.34,678.88 1311.10,678.21 1317.31,680.55 1327.66,690.24">
        </lane>
    </edge>
    <edge id="-71028777#2" from="cluster_1560224191_1560224195_2697454310_443598395" to="cluster_3351106797_5383669310" name="Carl-Scheele-Straße" priority="5" type="highway.unclassified" shape="1173.68,683.07 1182.04,682.88 1278.74,680.59">
        <lane id="-71028777#2_0" index="0" allow="pedestrian" speed="13.89" length="112.95" width="2.00" shape="1182.36,678.67 1278.64,676.39">
        </lane>
        <lane id="-71028777#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="112.95" shape="1182.41,681.27 1278.70,678.99">
        </lane>
    </edge>
    <edge id="142575655#1" from="4566425157" to="cluster_2648427259_2648427260_3180391891_3180391894_38919786" name="Abram-Joffe-Straße" priority="5" type="highway.unclassified" shape="1342.78,1111.04 1308.83,1079.85">
        <lane id="142575655#1_0" index="0" allow="pedestrian" speed="13.89" length="53.87" width="2.00" shape="1339.94,1114.13 1306.12,1083.06">
        </lane>
        <lane id="142575655#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="53.87" shape="1341.70,1112.22 1307.88,1081.15">
        </lane>
    </edge>
    <edge id="142575655#10" from="4004564033" to="cluster_1789928382_664166124_664166125_664166127" name="Abram-Joffe-Straße" priority="5" type="highway.unclassified" shape="1120.18,908.61 1084.26,876.97 1079.64,873.34">
        <lane id="142575655#10_0" index="0" allow="pedestrian" speed="13.89" length="59.58" width="2.00" shape="1117.29,911.66 1081.57,880.20">
        </lane>
        <lane id="142575655#10_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="59.58" shape="1119.01,909.71 1083.18,878.15">
        </lane>
    </edge>
    <edge id="142575655#4" from="cluster_2648427259_2648427260_3180391891_3180391894_38919786" to="833046588" name="Abram-Joffe-Straße" priority="5" type="highway.unclassified" shape="1298.60,1070.45 1249.00,1024.90">
        <lane id="142575655#4_0" index="0" allow="pedestrian" speed="13.89" length="75.17" width="2.00" shape="1295.51,1073.32 1246.27,1028.09">
        </lane>
        <lane id="142575655#4_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="75.17" shape="1297.27,1071.40 1248.03,1026.18">
        </lane>
    </edge>
    <edge id="142575655#5" from="833046588" to="833045584" name="Abram-Joffe-Straße" priority="5" type="highway.unclassified">
        <lane id="142575655#5_0" index="0" allow="pedestrian" speed="13.89" length="26.04" width="2.00" shape="1246.06,1027.90 1227.06,1010.53">
        </lane>
        <lane id="142575655#5_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="26.04" shape="1247.81,1025.98 1228.81,1008.61">
        </lane>
    </edge>
    <edge id="142575655#6" from="833045584" to="664166211" name="Abram-Joffe-Straße" priority="5" type="highway.unclassified" shape="1229.78,1007.33 1213.42,992.54 1211.07,990.42 1206.57,986.37">
        <lane id="142575655#6_0" index="0" allow="pedestrian" speed="13.89" length="31.27" width="2.00" shape="1226.85,1010.35 1210.60,995.66 1209.27,994.46">
        </lane>
        <lane id="142575655#6_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="31.27" shape="1228.60,1008.42 1212.35,993.73 1211.01,992.52">
        </lane>
    </edge>
    <edge id="142575655#7" from="664166211" to="5950267527" name="Abram-Joffe-Straße" priority="5" type="highway.unclassified" shape="1206.57,986.37 1199.75,980.31 1161.51,945.55 1144.83,930.38">
        <lane id="142575655#7_0" index="0" allow="pedestrian" speed="13.89" length="83.35" width="2.00" shape="1198.44,984.77 1196.94,983.43 1158.68,948.66 1142.12,933.59">
        </lane>
        <lane id="142575655#7_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="83.35" shape="1200.17,982.82 1198.68,981.50 1160.43,946.73 1143.86,931.66">
        </lane>
    </edge>
    <edge id="142575655#8" from="5950267527" to="664166202" name="Abram-Joffe-Straße" priority="5" type="highway.unclassified">
        <lane id="142575655#8_0" index="0" allow="pedestrian" speed="13.89" length="5.40" width="2.00" shape="1141.90,933.39 1138.11,929.96">
        </lane>
        <lane id="142575655#8_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="5.40" shape="1143.64,931.46 1139.86,928.03">
        </lane>
    </edge>
    <edge id="142575655#9" from="664166202" to="4004564033" name="Abram-Joffe-Straße" priority="5" type="highway.unclassified">
        <lane id="142575655#9_0" index="0" allow="pedestrian" speed="13.89" length="27.49" width="2.00" shape="1137.95,929.81 1117.52,911.86">
        </lane>
        <lane id="142575655#9_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="27.49" shape="1139.67,927.86 1119.24,909.91">
        </lane>
    </edge>
    <edge id="142575656#10" from="283720461" to="1560224022" name="Albert-Einstein-Straße" priority="5" type="highway.unclassified">
        <lane id="142575656#10_0" index="0" allow="pedestrian" speed="13.89" length="25.66" width="2.00" shape="1572.53,619.17 1558.69,607.07">
        </lane>
        <lane id="142575656#10_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="25.66" shape="1574.24,617.21 1560.40,605.11">
        </lane>
    </edge>
    <edge id="142575656#11" from="1560224022" to="1568241535" name="Albert-Einstein-Straße" priority="5" type="highway.unclassified">
        <lane id="142575656#11_0" index="0" allow="pedestrian" speed="13.89" length="33.58" width="2.00" shape="1547.89,597.56 1528.24,580.14">
        </lane>
        <lane id="142575656#11_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="33.58" shape="1549.61,595.61 1529.97,578.19">
        </lane>
    </edge>
    <edge id="142575656#12" from="1568241535" to="cluster_1560223947_2399724246" name="Albert-Einstein-Straße" priority="5" type="highway.unclassified" shape="1530.93,576.91 1512.26,561.28">
        <lane id="142575656#12_0" index="0" allow="pedestrian" speed="13.89" length="26.46" width="2.00" shape="1528.13,580.05 1515.12,569.16">
        </lane>
        <lane id="142575656#12_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="26.46" shape="1529.80,578.05 1516.79,567.16">
        </lane>
    </edge>
    <edge id="142575656#14" from="cluster_1560223947_2399724246" to="1560223884" name="Albert-Einstein-Straße" priority="5" type="highway.unclassified" shape="1509.04,558.54 1476.29,530.66">
        <lane id="142575656#14_0" index="0" allow="pedestrian" speed="13.89" length="45.12" width="2.00" shape="1504.06,559.82 1473.68,533.95">
        </lane>
        <lane id="142575656#14_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="45.12" shape="1505.75,557.84 1475.36,531.97">
        </lane>
    </edge>
    <edge id="142575656#15" from="1560223884" to="cluster_1292264930_1311765040_1610131638_350553969_5546255285_5546255410" name="Albert-Einstein-Straße" priority="5" type="highway.unclassified" shape="1476.29,530.66 1449.34,508.40 1442.44,502.70">
        <lane id="142575656#15_0" index="0" allow="pedestrian" speed="13.89" length="50.95" width="2.00" shape="1473.50,533.81 1446.67,511.64 1445.32,510.53">
        </lane>
        <lane id="142575656#15_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="50.95" shape="1475.16,531.80 1448.32,509.63 1446.98,508.52">
        </lane>
    </edge>
    <edge id="142575656#5" from="cluster_1560224280_499495781" to="1451168462" name="Albert-Einstein-Straße" priority="5" type="highway.unclassified" shape="1713.58,738.98 1698.11,723.95">
        <lane id="142575656#5_0" index="0" allow="pedestrian" speed="13.89" length="24.69" width="2.00" shape="1712.89,744.17 1695.29,727.07">
        </lane>
        <lane id="142575656#5_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="24.69" shape="1714.70,742.30 1697.10,725.20">
        </lane>
    </edge>
    <edge id="142575656#6" from="1451168462" to="1560224207" name="Albert-Einstein-Straße" priority="5" type="highway.unclassified">
        <lane id="142575656#6_0" index="0" allow="pedestrian" speed="13.89" length="59.86" width="2.00" shape="1695.08,726.86 1657.58,690.46">
        </lane>
        <lane id="142575656#6_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="59.86" shape="1696.89,724.99 1659.39,688.59">
        </lane>
    </edge>
    <edge id="142575656#7" from="1560224207" to="283719736" name="Albert-Einstein-Straße" priority="5" type="highway.unclassified">
        <lane id="142575656#7_0" index="0" allow="pedestrian" speed="13.89" length="65.27" width="2.00" shape="1646.79,680.81 1602.16,644.15">
        </lane>
        <lane id="142575656#7_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="65.27" shape="1648.44,678.80 1603.81,642.14">
        </lane>
    </edge>
    <edge id="142575656#8" from="283719736" to="1568241573" name="Albert-Einstein-Straße" priority="5" type="highway.unclassified">
        <lane id="142575656#8_0" index="0" allow="pedestrian" speed="13.89" length="27.33" width="2.00" shape="1601.88,643.92 1581.33,626.30">
        </lane>
        <lane id="142575656#8_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="27.33" shape="1603.57,641.94 1583.03,624.33">
        </lane>
    </edge>
    <edge id="142575656#9" from="1568241573" to="283720461" name="Albert-Einstein-Straße" priority="5" type="highway.unclassified">
        <lane id="142575656#9_0" index="0" allow="pedestrian" speed="13.89" length="11.05" width="2.00" shape="1581.23,626.21 1572.83,619.42">
        </lane>
        <lane id="142575656#9_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="11.05" shape="1582.86,624.19 1574.46,617.40">
        </lane>
    </edge>
    <edge id="142575659#0" from="38919841" to="1472997321" name="Carl-Scheele-Straße" priority="5" type="highway.unclassified">
        <lane id="142575659#0_0" index="0" allow="pedestrian" speed="13.89" length="37.80" width="2.00" shape="1053.94,686.89 1020.46,670.47">
        </lane>
        <lane id="142575659#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="37.80" shape="1055.08,684.55 1021.61,668.13">
        </lane>
    </edge>
    <edge id="142575659#1" from="1472997321" to="38919854" name="Carl-Scheele-Straße" priority="5" type="highway.unclassified">
        <lane id="142575659#1_0" index="0" allow="pedestrian" speed="13.89" length="92.83" width="2.00" shape="1020.33,670.40 937.01,629.48">
        </lane>
        <lane id="142575659#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="92.83" shape="1021.47,668.07 938.15,627.15">
        </lane>
    </edge>
    <edge id="142575674#0" from="1560224022" to="283721348" name="Gottfried-Leibniz-Straße" priority="5" type="highway.unclassified">
        <lane id="142575674#0_0" index="0" allow="pedestrian" speed="13.89" length="7.83" width="2.00" shape="1554.43,607.36 1554.11,607.72">
        </lane>
        <lane id="142575674#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="7.83" shape="1552.49,605.64 1552.17,606.00">
        </lane>
    </edge>
    <edge id="142575674#1" from="283721348" to="5750123851" name="Gottfried-Leibniz-Straße" priority="5" type="highway.unclassified">
        <lane id="142575674#1_0" index="0" allow="pedestrian" speed="13.89" length="59.13" width="2.00" shape="1553.93,607.93 1515.20,652.21">
        </lane>
        <lane id="142575674#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="59.13" shape="1551.98,606.22 1513.24,650.50">
        </lane>
    </edge>
    <edge id="142575674#2" from="5750123851" to="1560224186" name="Gottfried-Leibniz-Straße" priority="5" type="highway.unclassified">
        <lane id="142575674#2_0" index="0" allow="pedestrian" speed="13.89" length="29.41" width="2.00" shape="1515.00,652.44 1500.52,668.99">
        </lane>
        <lane id="142575674#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="29.41" shape="1513.05,650.73 1498.56,667.27">
        </lane>
    </edge>
    <edge id="142575674#3" from="1560224186" to="cluster_1704693650_1866350919_38920778_671564358" name="Gottfried-Leibniz-Straße" priority="5" type="highway.unclassified" shape="1492.57,671.69 1463.68,705.87 1461.96,707.89 1456.46,714.40">
        <lane id="142575674#3_0" index="0" allow="pedestrian" speed="13.89" length="64.34" width="2.00" shape="1491.23,679.78 1466.89,708.58 1465.28,710.47">
        </lane>
        <lane id="142575674#3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="64.34" shape="1489.25,678.10 1464.90,706.90 1463.29,708.79">
        </lane>
    </edge>
    <edge id="142575677#2" from="345618782" to="270931592" name="Hans-Schmidt-Straße" priority="4" type="highway.residential" shape="1653.26,1202.14 1651.11,1199.99 1608.09,1161.39 1583.43,1138.90 1516.24,1077.24">
        <lane id="142575677#2_0" index="0" allow="pedestrian" speed="13.89" length="185.41" width="2.00" shape="1650.29,1205.11 1648.22,1203.04 1605.27,1164.50 1580.60,1142.00 1513.51,1080.44">
        </lane>
        <lane id="142575677#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="185.41" shape="1652.13,1203.27 1650.01,1201.15 1607.02,1162.58 1582.35,1140.08 1515.27,1078.52">
        </lane>
    </edge>
    <edge id="142575677#3" from="270931592" to="38918537" name="Hans-Schmidt-Straße" priority="4" type="highway.residential">
        <lane id="142575677#3_0" index="0" allow="pedestrian" speed="13.89" length="50.58" width="2.00" shape="1513.28,1080.22 1481.92,1051.24">
        </lane>
        <lane id="142575677#3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="50.58" shape="1515.04,1078.31 1483.68,1049.33">
        </lane>
    </edge>
    <edge id="142575685#0" from="664166186" to="5478343756" name="Karl-Ziegler-Straße" priority="5" type="highway.unclassified" spreadType="center" shape="991.61,961.74 992.23,953.91 1034.07,907.28">
        <lane id="142575685#0_0" index="0" allow="pedestrian" speed="13.89" length="71.57" width="2.00" shape="990.19,959.40 990.68,953.24 1032.78,906.32">
        </lane>
        <lane id="142575685#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="71.57" shape="992.78,959.60 993.20,954.33 1034.71,908.06">
        </lane>
    </edge>
    <edge id="142575685#1" from="5478343756" to="cluster_1789928382_664166124_664166125_664166127" name="Karl-Ziegler-Straße" priority="5" type="highway.unclassified" spreadType="center" shape="1034.07,907.28 1063.68,874.25 1069.38,865.95">
        <lane id="142575685#1_0" index="0" allow="pedestrian" speed="13.89" length="57.78" width="2.00" shape="1032.98,906.10 1062.42,873.26 1063.60,871.54">
        </lane>
        <lane id="142575685#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="57.78" shape="1034.91,907.84 1064.47,874.87 1065.69,873.09">
        </lane>
    </edge>
    <edge id="142575686#0" from="cluster_1789928382_664166124_664166125_664166127" to="4004564028" name="Karl-Ziegler-Straße" priority="5" type="highway.unclassified" spreadType="center" shape="1080.45,873.93 1073.62,883.17 1054.20,903.23">
        <lane id="142575686#0_0" index="0" allow="pedestrian" speed="13.89" length="42.81" width="2.00" shape="1076.92,881.39 1074.84,884.21 1055.45,904.24">
        </lane>
        <lane id="142575686#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="42.81" shape="1074.83,879.85 1072.86,882.52 1053.59,902.43">
        </lane>
    </edge>
    <edge id="142575686#1" from="4004564028" to="5478343755" name="Karl-Ziegler-Straße" priority="5" type="highway.unclassified" spreadType="center" shape="1054.21,903.21 1043.08,915.21">
        <lane id="142575686#1_0" index="0" allow="pedestrian" speed="13.89" length="18.09" width="2.00" shape="1055.28,904.41 1044.36,916.19">
        </lane>
        <lane id="142575686#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="18.09" shape="1053.38,902.64 1042.45,914.42">
        </lane>
    </edge>
    <edge id="142575686#2" from="5478343755" to="4004564065" name="Karl-Ziegler-Straße" priority="5" type="highway.unclassified" spreadType="center" shape="1043.08,915.21 1021.71,938.27">
        <lane id="142575686#2_0" index="0" allow="pedestrian" speed="13.89" length="33.16" width="2.00" shape="1044.15,916.41 1022.99,939.25">
        </lane>
        <lane id="142575686#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="33.16" shape="1042.24,914.64 1021.08,937.48">
        </lane>
    </edge>
    <edge id="142575686#3" from="4004564065" to="4004564092" name="Karl-Ziegler-Straße" priority="5" type="highway.unclassified" spreadType="center" shape="1021.71,938.27 1011.83,948.92">
        <lane id="142575686#3_0" index="0" allow="pedestrian" speed="13.89" length="16.25" width="2.00" shape="1022.78,939.47 1013.10,949.90">
        </lane>
        <lane id="142575686#3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="16.25" shape="1020.87,937.70 1011.19,948.13">
        </lane>
    </edge>
    <edge id="142575686#4" from="4004564092" to="664166186" name="Karl-Ziegler-Straße" priority="5" type="highway.unclassified" spreadType="center" shape="1011.83,948.93 1000.52,960.88 992.85,962.79">
        <lane id="142575686#4_0" index="0" allow="pedestrian" speed="13.89" length="25.44" width="2.00" shape="1012.89,950.13 1001.36,962.32 995.39,963.81">
        </lane>
        <lane id="142575686#4_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="25.44" shape="1011.00,948.35 999.99,959.98 994.76,961.28">
        </lane>
    </edge>
    <edge id="142575687#0" from="cluster_1560225008_671564380" to="671564381" name="Katharina-Boll-Dornberger-Straße" priority="5" type="highway.unclassified" shape="1398.36,969.86 1332.35,1042.60">
        <lane id="142575687#0_0" index="0" allow="pedestrian" speed="13.89" length="101.88" width="2.00" shape="1396.50,978.16 1335.56,1045.32">
        </lane>
        <lane id="142575687#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="101.88" shape="1394.57,976.42 1333.63,1043.57">
        </lane>
    </edge>
    <edge id="142575687#1" from="671564381" to="cluster_2648427259_2648427260_3180391891_3180391894_38919786" name="Katharina-Boll-Dornberger-Straße" priority="5" type="highway.unclassified" shape="1332.35,1042.60 1308.79,1069.38 1303.79,1075.22">
        <lane id="142575687#1_0" index="0" allow="pedestrian" speed="13.89" length="46.95" width="2.00" shape="1335.41,1045.48 1311.96,1072.13 1311.78,1072.34">
        </lane>
        <lane id="142575687#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="46.95" shape="1333.46,1043.77 1310.00,1070.43 1309.81,1070.65">
        </lane>
    </edge>
    <edge id="142575688#0" from="1560224186" to="294829881" name="Kekuléstraße" priority="5" type="highway.unclassified">
        <lane id="142575688#0_0" index="0" allow="pedestrian" speed="13.89" length="55.22" width="2.00" shape="1484.36,669.95 1448.80,637.97">
        </lane>
        <lane id="142575688#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="55.22" shape="1486.09,668.02 1450.54,636.04">
        </lane>
    </edge>
    <edge id="142575688#1" from="294829881" to="1560224026" name="Kekuléstraße" priority="5" type="highway.unclassified">
        <lane id="142575688#1_0" index="0" allow="pedestrian" speed="13.89" length="49.22" width="2.00" shape="1448.69,637.87 1411.44,606.13">
        </lane>
        <lane id="142575688#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="49.22" shape="1450.37,635.89 1413.13,604.15">
        </lane>
    </edge>
    <edge id="142575688#2" from="1560224026" to="2531797968" name="Kekuléstraße" priority="5" type="highway.unclassified">
        <lane id="142575688#2_0" index="0" allow="pedestrian" speed="13.89" length="11.01" width="2.00" shape="1411.22,605.95 1403.04,599.03">
        </lane>
        <lane id="142575688#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="11.01" shape="1412.90,603.97 1404.72,597.05">
        </lane>
    </edge>
    <edge id="142575688#3" from="2531797968" to="1560223979" name="Kekuléstraße" priority="5" type="highway.unclassified" shape="1405.64,595.73 1386.94,579.94 1380.48,574.48">
        <lane id="142575688#3_0" index="0" allow="pedestrian" speed="13.89" length="32.93" width="2.00" shape="1402.82,598.84 1384.23,583.15 1383.31,582.37">
        </lane>
        <lane id="142575688#3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="32.93" shape="1404.49,596.86 1385.91,581.16 1384.99,580.38">
        </lane>
    </edge>
    <edge id="142575688#4" from="1560223979" to="1293775053" name="Kekuléstraße" priority="5" type="highway.unclassified" shape="1380.48,574.48 1372.78,567.74 1346.55,545.27">
        <lane id="142575688#4_0" index="0" allow="pedestrian" speed="13.89" length="44.77" width="2.00" shape="1372.27,572.87 1370.03,570.92 1343.93,548.56">
        </lane>
        <lane id="142575688#4_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="44.77" shape="1373.98,570.92 1371.73,568.95 1345.62,546.58">
        </lane>
    </edge>
    <edge id="142575688#5" from="1293775053" to="1293775041" name="Kekuléstraße" priority="5" type="highway.unclassified">
        <lane id="142575688#5_0" index="0" allow="pedestrian" speed="13.89" length="33.73" width="2.00" shape="1343.69,548.35 1318.39,526.49">
        </lane>
        <lane id="142575688#5_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="33.73" shape="1345.39,546.38 1320.09,524.53">
        </lane>
    </edge>
    <edge id="142575688#6" from="1293775041" to="1293775016" name="Kekuléstraße" priority="5" type="highway.unclassified">
        <lane id="142575688#6_0" index="0" allow="pedestrian" speed="13.89" length="31.56" width="2.00" shape="1318.19,526.33 1294.31,506.11">
        </lane>
        <lane id="142575688#6_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="31.56" shape="1319.87,524.35 1295.99,504.13">
        </lane>
    </edge>
    <edge id="142575688#7" from="1293775016" to="1292264947" name="Kekuléstraße" priority="5" type="highway.unclassified">
        <lane id="142575688#7_0" index="0" allow="pedestrian" speed="13.89" length="12.48" width="2.00" shape="1294.00,505.84 1284.90,497.48">
        </lane>
        <lane id="142575688#7_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="12.48" shape="1295.76,503.93 1286.66,495.57">
        </lane>
    </edge>
    <edge id="142575689" from="1560224485" to="38919594" name="Kroneckerstraße" priority="5" type="highway.unclassified" shape="1340.53,839.67 1319.45,819.02 1314.05,814.06 1271.70,774.97 1265.83,769.39">
        <lane id="142575689_0" index="0" allow="pedestrian" speed="13.89" length="99.63" width="2.00" shape="1332.38,837.56 1316.56,822.07 1311.21,817.15 1268.83,778.04 1268.03,777.28">
        </lane>
        <lane id="142575689_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="99.63" shape="1334.20,835.71 1318.35,820.18 1312.97,815.24 1270.61,776.14 1269.82,775.39">
        </lane>
    </edge>
    <edge id="142575690#5" from="cluster_1568241533_283018932_607638014" to="1568241558" name="Ludwig-Boltzmann-Straße" priority="5" type="highway.unclassified" shape="973.34,594.65 1008.51,602.63">
        <lane id="142575690#5_0" index="0" allow="pedestrian" speed="13.89" length="40.09" width="2.00" shape="972.62,590.18 1009.30,598.50">
        </lane>
        <lane id="142575690#5_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="40.09" shape="972.05,592.72 1008.72,601.04">
        </lane>
    </edge>
    <edge id="142575690#6" from="1568241558" to="283018933" name="Ludwig-Boltzmann-Straße" priority="5" type="highway.unclassified" shape="1008.51,602.63 1056.29,613.88 1092.43,627.76">
        <lane id="142575690#6_0" index="0" allow="pedestrian" speed="13.89" length="87.80" width="2.00" shape="1009.61,598.57 1057.53,609.86 1093.80,623.79">
        </lane>
        <lane id="142575690#6_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="87.80" shape="1009.02,601.11 1056.76,612.35 1092.86,626.21">
        </lane>
    </edge>
    <edge id="142575690#7" from="283018933" to="1370020156" name="Ludwig-Boltzmann-Straße" priority="5" type="highway.unclassified">
        <lane id="142575690#7_0" index="0" allow="pedestrian" speed="13.89" length="63.52" width="2.00" shape="1094.07,623.89 1153.11,646.49">
        </lane>
        <lane id="142575690#7_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="63.52" shape="1093.14,626.32 1152.18,648.92">
        </lane>
    </edge>
    <edge id="142575690#8" from="1370020156" to="1560224141" name="Ludwig-Boltzmann-Straße" priority="5" type="highway.unclassified">
        <lane id="142575690#8_0" index="0" allow="pedestrian" speed="13.89" length="24.52" width="2.00" shape="1153.35,646.58 1170.53,652.92">
        </lane>
        <lane id="142575690#8_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="24.52" shape="1152.45,649.02 1169.63,655.36">
        </lane>
    </edge>
    <edge id="142575691#0" from="1560224076" to="4931609738" name="Magnusstraße" priority="5" type="highway.unclassified" shape="1329.15,634.47 1337.01,625.52 1349.12,611.75">
        <lane id="142575691#0_0" index="0" allow="pedestrian" speed="13.89" length="30.25" width="2.00" shape="1331.38,625.57 1333.86,622.75 1345.87,609.08">
        </lane>
        <lane id="142575691#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="30.25" shape="1333.33,627.28 1335.81,624.46 1347.83,610.80">
        </lane>
    </edge>
    <edge id="142575691#1" from="4931609738" to="1560223979" name="Magnusstraße" priority="5" type="highway.unclassified" shape="1349.12,611.75 1377.12,578.48 1380.48,574.48">
        <lane id="142575691#1_0" index="0" allow="pedestrian" speed="13.89" length="48.71" width="2.00" shape="1346.00,608.94 1372.62,577.30">
        </lane>
        <lane id="142575691#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="48.71" shape="1347.98,610.61 1374.61,578.97">
        </lane>
    </edge>
    <edge id="142575691#2" from="1560223979" to="cluster_1292264930_1311765040_1610131638_350553969_5546255285_5546255410" name="Magnusstraße" priority="5" type="highway.unclassified" shape="1380.48,574.48 1385.97,568.12 1423.69,524.32">
        <lane id="142575691#2_0" index="0" allow="pedestrian" speed="13.89" length="85.10" width="2.00" shape="1382.04,566.24 1382.79,565.38 1420.51,521.58">
        </lane>
        <lane id="142575691#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="85.10" shape="1384.01,567.94 1384.76,567.08 1422.48,523.28">
        </lane>
    </edge>
    <edge id="142575692#0" from="1560224004" to="3188106061" name="Max-Born-Straße" priority="5" type="highway.unclassified" spreadType="center" shape="1240.14,591.89 1232.50,591.85 1226.94,592.86 1223.53,594.42 1220.36,596.60 1216.63,600.42 1213.52,604.60 1181.92,668.64">
        <lane id="142575692#0_0" index="0" allow="pedestrian" speed="13.89" length="103.78" width="2.00" shape="1227.01,594.59 1224.32,595.82 1221.40,597.83 1217.85,601.46 1214.89,605.44 1183.42,669.21">
        </lane>
        <lane id="142575692#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="103.78" shape="1226.99,591.83 1226.64,591.90 1223.03,593.55 1219.71,595.83 1215.87,599.77 1212.66,604.08 1181.09,668.06">
        </lane>
    </edge>
    <edge id="142575692#2" from="3188106061" to="cluster_1560224191_1560224195_2697454310_443598395" name="Max-Born-Straße" priority="5" type="highway.unclassified" spreadType="center" shape="1181.92,668.64 1174.57,683.51">
        <lane id="142575692#2_0" index="0" allow="pedestrian" speed="13.89" length="21.33" width="2.00" shape="1183.29,669.48 1180.32,675.49">
        </lane>
        <lane id="142575692#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="21.33" shape="1180.96,668.33 1177.97,674.37">
        </lane>
    </edge>
    <edge id="142575692#3" from="cluster_1560224191_1560224195_2697454310_443598395" to="cluster_1560224281_2471305128" name="Max-Born-Straße" priority="5" type="highway.unclassified" spreadType="center" shape="1174.58,683.51 1143.54,746.71">
        <lane id="142575692#3_0" index="0" allow="pedestrian" speed="13.89" length="71.59" width="2.00" shape="1169.51,697.46 1144.98,747.42">
        </lane>
        <lane id="142575692#3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="71.59" shape="1167.18,696.31 1142.64,746.27">
        </lane>
    </edge>
    <edge id="142575692#5" from="cluster_1560224281_2471305128" to="1560224319" name="Max-Born-Straße" priority="5" type="highway.unclassified" spreadType="center" shape="1141.68,750.48 1130.23,773.83">
        <lane id="142575692#5_0" index="0" allow="pedestrian" speed="13.89" length="29.20" width="2.00" shape="1143.12,751.18 1131.73,774.40">
        </lane>
        <lane id="142575692#5_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="29.20" shape="1140.78,750.04 1129.40,773.26">
        </lane>
    </edge>
    <edge id="142575692#6" from="1560224319" to="cluster_1789928382_664166124_664166125_664166127" name="Max-Born-Straße" priority="5" type="highway.unclassified" spreadType="center" shape="1130.22,773.83 1083.79,866.59 1080.56,873.75">
        <lane id="142575692#6_0" index="0" allow="pedestrian" speed="13.89" length="113.98" width="2.00" shape="1131.59,774.68 1085.24,867.28 1085.17,867.41">
        </lane>
        <lane id="142575692#6_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="113.98" shape="1129.26,773.51 1082.93,866.08">
        </lane>
    </edge>
    <edge id="142575693#0" from="cluster_1789928382_664166124_664166125_664166127" to="1560224386" name="Max-Born-Straße" priority="5" type="highway.unclassified" spreadType="center" shape="1069.35,866.01 1073.25,859.42 1101.90,805.39">
        <lane id="142575693#0_0" index="0" allow="pedestrian" speed="13.89" length="72.77" width="2.00" shape="1071.48,859.27 1071.85,858.64 1100.42,804.76">
        </lane>
        <lane id="142575693#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="72.77" shape="1073.72,860.60 1074.12,859.91 1102.72,805.98">
        </lane>
    </edge>
    <edge id="142575693#1" from="1560224386" to="837749839" name="Max-Born-Straße" priority="5" type="highway.unclassified" spreadType="center" shape="1101.88,805.42 1133.16,740.84">
        <lane id="142575693#1_0" index="0" allow="pedestrian" speed="13.89" length="73.50" width="2.00" shape="1100.50,804.60 1131.66,740.27">
        </lane>
        <lane id="142575693#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="73.50" shape="1102.84,805.73 1134.00,741.40">
        </lane>
    </edge>
    <edge id="142575693#2" from="837749839" to="cluster_1560224191_1560224195_2697454310_443598395" name="Max-Born-Straße" priority="5" type="highway.unclassified" spreadType="center" shape="1133.17,740.83 1161.85,682.78">
        <lane id="142575693#2_0" index="0" allow="pedestrian" speed="13.89" length="69.37" width="2.00" shape="1131.80,739.99 1156.07,690.86">
        </lane>
        <lane id="142575693#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="69.37" shape="1134.13,741.15 1158.41,692.00">
        </lane>
    </edge>
    <edge id="142575693#3" from="cluster_1560224191_1560224195_2697454310_443598395" to="1560224152" name="Max-Born-Straße" priority="5" type="highway.unclassified" spreadType="center" shape="1161.85,682.79 1169.63,666.56">
        <lane id="142575693#3_0" index="0" allow="pedestrian" speed="13.89" length="17.92" width="2.00" shape="1166.70,668.96 1168.19,665.87">
        </lane>
        <lane id="142575693#3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="17.92" shape="1169.05,670.09 1170.53,666.99">
        </lane>
    </edge>
    <edge id="142575693#4" from="1560224152" to="1560224141" name="Max-Born-Straße" priority="5" type="highway.unclassified" spreadType="center" shape="1169.64,666.52 1173.87,658.49">
        <lane id="142575693#4_0" index="0" allow="pedestrian" speed="13.89" length="10.16" width="2.00" shape="1168.22,665.77 1169.79,662.79">
        </lane>
        <lane id="142575693#4_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="10.16" shape="1170.52,666.99 1172.09,664.01">
        </lane>
    </edge>
    <edge id="142575693#5" from="1560224141" to="38919703" name="Max-Born-Straße" priority="5" type="highway.unclassified" spreadType="center" shape="1173.85,658.52 1209.47,585.23 1212.11,579.80 1215.15,572.95">
        <lane id="142575693#5_0" index="0" allow="pedestrian" speed="13.89" length="95.16" width="2.00" shape="1175.41,651.65 1208.03,584.53 1210.37,579.72">
        </lane>
        <lane id="142575693#5_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="95.16" shape="1177.75,652.78 1210.37,585.67 1212.75,580.77">
        </lane>
    </edge>
    <edge id="142575701#0" from="cluster_1560225011_38918531" to="cluster_5383645778_702256928" name="Rumplerzeile" priority="3" type="highway.living_street" shape="1547.93,966.59 1526.31,946.29">
        <lane id="142575701#0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="2.78" length="30.57" shape="1541.23,962.50 1525.21,947.46">
        </lane>
    </edge>
    <edge id="142575701#2" from="cluster_5383645778_702256928" to="1560224850" name="Rumplerzeile" priority="3" type="highway.living_street" shape="1525.37,945.41 1509.11,930.26">
        <lane id="142575701#2_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="2.78" length="22.87" shape="1524.28,946.58 1508.12,931.53">
        </lane>
    </edge>
    <edge id="142575701#3" from="1560224850" to="671564384" name="Rumplerzeile" priority="3" type="highway.living_street">
        <lane id="142575701#3_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="2.78" length="69.78" shape="1507.93,931.35 1461.63,889.52">
        </lane>
    </edge>
    <edge id="142575704#0" from="1560224383" to="5059158624" name="Volmerstraße" priority="5" type="highway.unclassified">
        <lane id="142575704#0_0" index="0" allow="pedestrian" speed="13.89" length="83.69" width="2.00" shape="1556.93,787.28 1607.04,730.46">
        </lane>
        <lane id="142575704#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="83.69" shape="1558.88,789.00 1608.99,732.18">
        </lane>
    </edge>
    <edge id="142575704#1" from="5059158624" to="1560224207" name="Volmerstraße" priority="5" type="highway.unclassified">
        <lane id="142575704#1_0" index="0" allow="pedestrian" speed="13.89" length="67.99" width="2.00" shape="1607.04,730.46 1647.08,685.06">
        </lane>
        <lane id="142575704#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="67.99" shape="1608.99,732.18 1649.03,686.78">
        </lane>
    </edge>
    <edge id="142575704#2" from="1560224207" to="5579116840" name="Volmerstraße" priority="5" type="highway.unclassified">
        <lane id="142575704#2_0" index="0" allow="pedestrian" speed="13.89" length="79.08" width="2.00" shape="1656.56,674.10 1703.04,619.18">
        </lane>
        <lane id="142575704#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="79.08" shape="1658.54,675.78 1705.03,620.86">
        </lane>
    </edge>
    <edge id="142575710#0" from="cluster_1560224635_270506136" to="cluster_1560225008_671564380" name="Zum Großen Windkanal" priority="4" type="highway.residential" shape="1300.65,881.92 1385.88,958.85">
        <lane id="142575710#0_0" index="0" allow="pedestrian" speed="13.89" length="124.31" width="2.00" shape="1308.81,883.63 1383.44,950.99">
        </lane>
        <lane id="142575710#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="124.31" shape="1307.07,885.56 1381.70,952.92">
        </lane>
    </edge>
    <edge id="142575710#2" from="cluster_1560225008_671564380" to="5383645779" name="Zum Großen Windkanal" priority="4" type="highway.residential" shape="1398.36,969.86 1413.82,983.69">
        <lane id="142575710#2_0" index="0" allow="pedestrian" speed="13.89" length="29.06" width="2.00" shape="1406.50,971.51 1416.51,980.46">
        </lane>
        <lane id="142575710#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="29.06" shape="1404.77,973.44 1414.77,982.40">
        </lane>
    </edge>
    <edge id="142575710#3" from="5383645779" to="581795665" name="Zum Großen Windkanal" priority="4" type="highway.residential">
        <lane id="142575710#3_0" index="0" allow="pedestrian" speed="13.89" length="31.23" width="2.00" shape="1416.73,980.66 1439.77,1001.30">
        </lane>
        <lane id="142575710#3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="31.23" shape="1415.00,982.60 1438.04,1003.24">
        </lane>
    </edge>
    <edge id="142575710#4" from="581795665" to="5383645783" name="Zum Großen Windkanal" priority="4" type="highway.residential">
        <lane id="142575710#4_0" index="0" allow="pedestrian" speed="13.89" length="19.54" width="2.00" shape="1440.02,1001.53 1454.23,1014.50">
        </lane>
        <lane id="142575710#4_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="19.54" shape="1438.27,1003.45 1452.48,1016.42">
        </lane>
    </edge>
    <edge id="142575710#5" from="5383645783" to="38918537" name="Zum Großen Windkanal" priority="4" type="highway.residential">
        <lane id="142575710#5_0" index="0" allow="pedestrian" speed="13.89" length="37.37" width="2.00" shape="1454.45,1014.70 1476.08,1034.46">
        </lane>
        <lane id="142575710#5_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="37.37" shape="1452.70,1016.62 1474.32,1036.38">
        </lane>
    </edge>
    <edge id="143308493#0" from="cluster_1560225008_671564380" to="5383645781" name="Erich-Thilo-Straße" priority="4" type="highway.residential" shape="1385.88,958.85 1441.69,899.96">
        <lane id="143308493#0_0" index="0" allow="pedestrian" speed="13.89" length="84.65" width="2.00" shape="1387.97,950.54 1438.54,897.18">
        </lane>
        <lane id="143308493#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="84.65" shape="1389.85,952.33 1440.43,898.97">
        </lane>
    </edge>
    <edge id="143308493#1" from="5383645781" to="671564384" name="Erich-Thilo-Straße" priority="4" type="highway.residential">
        <lane id="143308493#1_0" index="0" allow="pedestrian" speed="13.89" length="22.72" width="2.00" shape="1438.75,896.96 1450.79,884.27">
        </lane>
        <lane id="143308493#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="22.72" shape="1440.63,898.75 1452.68,886.06">
        </lane>
    </edge>
    <edge id="143308493#2" from="671564384" to="702256926" name="Erich-Thilo-Straße" priority="4" type="highway.residential">
        <lane id="143308493#2_0" index="0" allow="pedestrian" speed="13.89" length="75.91" width="2.00" shape="1457.81,876.77 1505.66,824.96">
        </lane>
        <lane id="143308493#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="75.91" shape="1459.72,878.53 1507.57,826.72">
        </lane>
    </edge>
    <edge id="143308493#3" from="702256926" to="671564363" name="Erich-Thilo-Straße" priority="4" type="highway.residential">
        <lane id="143308493#3_0" index="0" allow="pedestrian" speed="13.89" length="34.55" width="2.00" shape="1505.91,824.68 1524.56,805.56">
        </lane>
        <lane id="143308493#3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="34.55" shape="1507.78,826.50 1526.42,807.37">
        </lane>
    </edge>
    <edge id="143308505#0" from="cluster_1560223947_2399724246" to="1568241433" name="Gustav-Kirchhoff-Straße" priority="5" type="highway.unclassified" shape="1512.26,561.28 1538.93,530.05">
        <lane id="143308505#0_0" index="0" allow="pedestrian" speed="13.89" length="41.37" width="2.00" shape="1513.78,553.04 1535.64,527.44">
        </lane>
        <lane id="143308505#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="41.37" shape="1515.75,554.73 1537.62,529.12">
        </lane>
    </edge>
    <edge id="143308505#1" from="1568241433" to="5579116901" name="Gustav-Kirchhoff-Straße" priority="5" type="highway.unclassified">
        <lane id="143308505#1_0" index="0" allow="pedestrian" speed="13.89" length="17.24" width="2.00" shape="1535.83,527.21 1546.91,514.21">
        </lane>
        <lane id="143308505#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="17.24" shape="1537.81,528.90 1548.89,515.89">
        </lane>
    </edge>
    <edge id="143308505#2" from="5579116901" to="1568241390" name="Gustav-Kirchhoff-Straße" priority="5" type="highway.unclassified">
        <lane id="143308505#2_0" index="0" allow="pedestrian" speed="13.89" length="26.00" width="2.00" shape="1546.91,514.21 1563.77,494.42">
        </lane>
        <lane id="143308505#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="26.00" shape="1548.89,515.89 1565.75,496.10">
        </lane>
    </edge>
    <edge id="143308521#6" from="2127600832" to="1560224444" name="Johann-Hittorf-Straße" priority="5" type="highway.unclassified">
        <lane id="143308521#6_0" index="0" allow="pedestrian" speed="13.89" length="10.94" width="2.00" shape="994.16,824.75 1003.81,829.59">
        </lane>
        <lane id="143308521#6_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="10.94" shape="993.00,827.07 1002.65,831.91">
        </lane>
    </edge>
    <edge id="143308521#7" from="1560224444" to="1682009714" name="Johann-Hittorf-Straße" priority="5" type="highway.unclassified">
        <lane id="143308521#7_0" index="0" allow="pedestrian" speed="13.89" length="43.58" width="2.00" shape="1004.03,829.70 1042.95,848.63">
        </lane>
        <lane id="143308521#7_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="43.58" shape="1002.89,832.04 1041.82,850.97">
        </lane>
    </edge>
    <edge id="143308521#8" from="1682009714" to="cluster_1789928382_664166124_664166125_664166127" name="Johann-Hittorf-Straße" priority="5" type="highway.unclassified" shape="1041.25,852.47 1061.14,862.22 1070.21,866.52">
        <lane id="143308521#8_0" index="0" allow="pedestrian" speed="13.89" length="37.95" width="2.00" shape="1043.23,848.76 1062.96,858.44 1066.15,859.95">
        </lane>
        <lane id="143308521#8_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="37.95" shape="1042.09,851.10 1061.83,860.78 1065.03,862.30">
        </lane>
    </edge>
    <edge id="143308527#0" from="cluster_1560225011_38918531" to="4467680973" name="Merlitzstraße" priority="5" type="highway.unclassified" shape="1550.72,963.62 1571.07,982.40">
        <lane id="143308527#0_0" index="0" allow="pedestrian" speed="13.89" length="27.97" width="2.00" shape="1559.20,965.73 1573.81,979.21">
        </lane>
        <lane id="143308527#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="27.97" shape="1557.44,967.64 1572.04,981.12">
        </lane>
    </edge>
    <edge id="143308527#1" from="4467680973" to="287944371" name="Merlitzstraße" priority="5" type="highway.unclassified">
        <lane id="143308527#1_0" index="0" allow="pedestrian" speed="13.89" length="24.38" width="2.00" shape="1574.03,979.42 1591.73,995.77">
        </lane>
        <lane id="143308527#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="24.38" shape="1572.27,981.33 1589.97,997.68">
        </lane>
    </edge>
    <edge id="143308527#2" from="287944371" to="4467680971" name="Merlitzstraße" priority="5" type="highway.unclassified">
        <lane id="143308527#2_0" index="0" allow="pedestrian" speed="13.89" length="14.09" width="2.00" shape="1591.84,995.86 1602.24,1004.95">
        </lane>
        <lane id="143308527#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="14.09" shape="1590.13,997.82 1600.53,1006.91">
        </lane>
    </edge>
    <edge id="143308527#3" from="4467680971" to="cluster_1371616222_1568241856" name="Merlitzstraße" priority="5" type="highway.unclassified" shape="1599.59,1008.21 1604.50,1012.48">
        <lane id="143308527#3_0" index="0" allow="pedestrian" speed="13.89" length="9.06" width="2.00" shape="1602.46,1005.14 1607.26,1009.31">
        </lane>
        <lane id="143308527#3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="9.06" shape="1600.75,1007.10 1605.55,1011.27">
        </lane>
    </edge>
    <edge id="143308527#5" from="cluster_1371616222_1568241856" to="5379032869" name="Merlitzstraße" priority="5" type="highway.unclassified" shape="1608.26,1015.94 1631.79,1036.67">
        <lane id="143308527#5_0" index="0" allow="pedestrian" speed="13.89" length="33.91" width="2.00" shape="1611.04,1012.79 1634.57,1033.52">
        </lane>
        <lane id="143308527#5_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="33.91" shape="1609.32,1014.74 1632.85,1035.47">
        </lane>
    </edge>
    <edge id="143308527#6" from="5379032869" to="671564408" name="Merlitzstraße" priority="5" type="highway.unclassified">
        <lane id="143308527#6_0" index="0" allow="pedestrian" speed="13.89" length="33.87" width="2.00" shape="1634.57,1033.52 1659.88,1055.82">
        </lane>
        <lane id="143308527#6_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="33.87" shape="1632.85,1035.47 1658.16,1057.77">
        </lane>
    </edge>
    <edge id="143308527#7" from="671564408" to="1652675104" name="Merlitzstraße" priority="5" type="highway.unclassified" shape="1657.21,1059.06 1663.41,1064.75 1800.23,1188.27">
        <lane id="143308527#7_0" index="0" allow="pedestrian" speed="13.89" length="192.74" width="2.00" shape="1660.15,1056.06 1666.24,1061.64 1803.04,1185.15">
        </lane>
        <lane id="143308527#7_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="192.74" shape="1658.39,1057.98 1664.49,1063.57 1801.30,1187.08">
        </lane>
    </edge>
    <edge id="143308542#0" from="cluster_1560223815_1560223847_301292612_56231397" to="cluster_56231598_56242441_945141732_945141877" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1050.29,507.00 1061.15,509.63 1096.89,519.06 1127.63,526.79 1155.63,535.10">
        <lane id="143308542#0_0" index="0" allow="pedestrian" speed="13.89" length="125.02" width="3.00" shape="1056.68,505.26 1061.93,506.53 1097.69,515.96 1128.48,523.70 1156.40,531.99">
        </lane>
        <lane id="143308542#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="125.02" shape="1055.96,508.27 1061.17,509.53 1096.91,518.96 1127.66,526.69 1155.54,534.97">
        </lane>
        <lane id="143308542#0_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="125.02" shape="1055.20,511.38 1060.39,512.64 1096.12,522.06 1126.81,529.78 1154.75,538.07">
        </lane>
    </edge>
    <edge id="143308542#11" from="cluster_1704693650_1866350919_38920778_671564358" to="1523542379" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1457.22,713.11 1467.24,718.98 1482.94,728.17 1499.51,739.97 1518.65,757.91 1551.83,791.04">
        <lane id="143308542#11_0" index="0" allow="pedestrian" speed="13.89" length="130.38" width="3.00" shape="1465.61,714.32 1468.86,716.22 1484.68,725.48 1501.54,737.49 1520.88,755.61 1553.98,788.66">
        </lane>
        <lane id="143308542#11_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="130.38" shape="1464.04,716.99 1467.29,718.89 1482.99,728.09 1499.57,739.89 1518.72,757.84 1551.79,790.86">
        </lane>
        <lane id="143308542#11_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="130.38" shape="1462.42,719.75 1465.67,721.66 1481.25,730.78 1497.54,742.37 1516.49,760.14 1549.53,793.12">
        </lane>
    </edge>
    <edge id="143308542#13" from="1523542379" to="1560224383" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1551.81,791.02 1555.87,794.94">
        <lane id="143308542#13_0" index="0" allow="pedestrian" speed="13.89" length="8.17" width="3.00" shape="1553.53,788.24 1553.68,788.37">
        </lane>
        <lane id="143308542#13_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="8.17" shape="1551.38,790.47 1551.52,790.60">
        </lane>
        <lane id="143308542#13_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="8.17" shape="1549.16,792.77 1549.30,792.91">
        </lane>
    </edge>
    <edge id="143308542#14" from="1560224383" to="1560224468" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1555.88,794.95 1588.36,827.15">
        <lane id="143308542#14_0" index="0" allow="pedestrian" speed="13.89" length="47.40" width="3.00" shape="1562.64,797.15 1590.61,824.88">
        </lane>
        <lane id="143308542#14_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="47.40" shape="1560.46,799.35 1588.43,827.08">
        </lane>
        <lane id="143308542#14_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="47.40" shape="1558.21,801.62 1586.18,829.35">
        </lane>
    </edge>
    <edge id="143308542#15" from="1560224468" to="1560224501" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1588.36,827.15 1606.24,844.88">
        <lane id="143308542#15_0" index="0" allow="pedestrian" speed="13.89" length="28.02" width="3.00" shape="1590.61,824.88 1608.39,842.50">
        </lane>
        <lane id="143308542#15_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="28.02" shape="1588.43,827.08 1606.20,844.70">
        </lane>
        <lane id="143308542#15_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="28.02" shape="1586.18,829.35 1603.95,846.98">
        </lane>
    </edge>
    <edge id="143308542#16" from="1560224501" to="cluster_2697454314_2697454315_3246050920_3246050921_38918157_493585795_567607201_57343487_945141958_945142201" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1606.24,844.88 1612.35,850.93 1623.07,861.56 1626.50,864.96">
        <lane id="143308542#16_0" index="0" allow="pedestrian" speed="13.89" length="47.07" width="3.00" shape="1608.60,842.71 1614.60,848.66 1625.32,859.29 1629.69,863.62">
        </lane>
        <lane id="143308542#16_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="47.07" shape="1606.42,844.91 1612.42,850.86 1623.14,861.49 1627.45,865.76">
        </lane>
        <lane id="143308542#16_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="47.07" shape="1604.17,847.19 1610.17,853.13 1620.89,863.76 1625.13,867.97">
        </lane>
    </edge>
    <edge id="143308542#3" from="cluster_56231598_56242441_945141732_945141877" to="671564318" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1167.15,539.30 1194.88,550.16 1212.16,557.42">
        <lane id="143308542#3_0" index="0" allow="pedestrian" speed="13.89" length="58.56" width="3.00" shape="1168.32,536.32 1196.08,547.19 1213.26,554.41">
        </lane>
        <lane id="143308542#3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="58.56" shape="1167.19,539.21 1194.92,550.07 1212.06,557.27">
        </lane>
        <lane id="143308542#3_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="58.56" shape="1166.02,542.19 1193.71,553.03 1210.82,560.22">
        </lane>
    </edge>
    <edge id="143308542#4" from="671564318" to="945142211" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1212.24,557.46 1236.55,569.43 1256.93,581.17 1267.88,588.28 1272.66,591.38">
        <lane id="143308542#4_0" index="0" allow="pedestrian" speed="13.89" length="72.19" width="3.00" shape="1213.65,554.59 1238.06,566.61 1258.60,578.44 1269.62,585.60 1274.25,588.60">
        </lane>
        <lane id="143308542#4_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="72.19" shape="1212.28,557.37 1236.60,569.34 1256.98,581.08 1267.93,588.20 1272.57,591.20">
        </lane>
        <lane id="143308542#4_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="72.19" shape="1210.87,560.24 1235.09,572.17 1255.31,583.81 1266.19,590.88 1270.83,593.89">
        </lane>
    </edge>
    <edge id="143308542#6" from="945142211" to="945141561" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1272.71,591.41 1290.43,603.96 1323.97,628.94">
        <lane id="143308542#6_0" index="0" allow="pedestrian" speed="13.89" length="66.23" width="3.00" shape="1274.70,588.90 1292.31,601.37 1325.76,626.28">
        </lane>
        <lane id="143308542#6_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="66.23" shape="1272.91,591.43 1290.49,603.88 1323.91,628.77">
        </lane>
        <lane id="143308542#6_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="66.23" shape="1271.06,594.04 1288.61,606.47 1322.00,631.34">
        </lane>
    </edge>
    <edge id="143308542#7" from="945141561" to="1560224076" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1323.94,628.93 1330.02,633.25">
        <lane id="143308542#7_0" index="0" allow="pedestrian" speed="13.89" length="8.99" width="3.00" shape="1325.92,626.41 1326.91,627.11">
        </lane>
        <lane id="143308542#7_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="8.99" shape="1324.12,628.94 1325.11,629.64">
        </lane>
        <lane id="143308542#7_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="8.99" shape="1322.27,631.55 1323.26,632.25">
        </lane>
    </edge>
    <edge id="143308542#8" from="1560224076" to="cluster_1704693650_1866350919_38920778_671564358" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1330.04,633.27 1374.11,665.77 1395.69,679.09 1439.54,703.34 1443.39,705.47 1457.18,713.09">
        <lane id="143308542#8_0" index="0" allow="pedestrian" speed="13.89" length="152.79" width="3.00" shape="1337.77,634.99 1375.90,663.12 1397.31,676.33 1441.09,700.54 1444.94,702.67 1448.96,704.89">
        </lane>
        <lane id="143308542#8_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="152.79" shape="1335.93,637.49 1374.17,665.69 1395.74,679.00 1439.59,703.25 1443.44,705.38 1447.36,707.55">
        </lane>
        <lane id="143308542#8_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="152.79" shape="1334.03,640.06 1372.37,668.34 1394.12,681.77 1438.04,706.05 1441.89,708.18 1445.72,710.30">
        </lane>
    </edge>
    <edge id="143308546#10" from="1560224004" to="443598344" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1239.26,592.09 1232.69,587.23">
        <lane id="143308546#10_0" index="0" allow="pedestrian" speed="13.89" length="12.19" width="3.00" shape="1229.61,588.93 1229.45,588.81">
        </lane>
        <lane id="143308546#10_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="12.19" shape="1231.45,586.44 1231.29,586.32">
        </lane>
        <lane id="143308546#10_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="12.19" shape="1233.35,583.87 1233.19,583.75">
        </lane>
    </edge>
    <edge id="143308546#11" from="443598344" to="2697454308" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1232.62,587.17 1229.48,584.53">
        <lane id="143308546#11_0" index="0" allow="pedestrian" speed="13.89" length="6.79" width="3.00" shape="1230.56,589.62 1227.68,587.19">
        </lane>
        <lane id="143308546#11_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="6.79" shape="1232.56,587.25 1229.67,584.82">
        </lane>
        <lane id="143308546#11_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="6.79" shape="1234.61,584.80 1231.73,582.37">
        </lane>
    </edge>
    <edge id="143308546#12" from="2697454308" to="38919703" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1229.59,584.62 1215.20,574.58">
        <lane id="143308546#12_0" index="0" allow="pedestrian" speed="13.89" length="19.08" width="3.00" shape="1227.57,587.11 1216.93,579.69">
        </lane>
        <lane id="143308546#12_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="19.08" shape="1229.34,584.57 1218.70,577.15">
        </lane>
        <lane id="143308546#12_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="19.08" shape="1231.17,581.94 1220.53,574.52">
        </lane>
    </edge>
    <edge id="143308546#13" from="38919703" to="38920751" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1215.25,574.61 1206.84,569.18">
        <lane id="143308546#13_0" index="0" allow="pedestrian" speed="13.89" length="11.39" width="3.00" shape="1210.01,575.04 1205.47,572.11">
        </lane>
        <lane id="143308546#13_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="11.39" shape="1211.69,572.43 1207.15,569.50">
        </lane>
        <lane id="143308546#13_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="11.39" shape="1213.43,569.74 1208.89,566.81">
        </lane>
    </edge>
    <edge id="143308546#14" from="38920751" to="3351100946" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1207.02,569.28 1203.45,567.63">
        <lane id="143308546#14_0" index="0" allow="pedestrian" speed="13.89" length="6.43" width="3.00" shape="1205.29,572.01 1202.24,570.60">
        </lane>
        <lane id="143308546#14_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="6.43" shape="1206.59,569.19 1203.54,567.78">
        </lane>
        <lane id="143308546#14_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="6.43" shape="1207.93,566.29 1204.89,564.88">
        </lane>
    </edge>
    <edge id="143308546#15" from="3351100946" to="cluster_56231598_56242441_945141732_945141877" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1203.45,567.63 1199.48,565.79 1190.60,561.68 1163.15,551.17">
        <lane id="143308546#15_0" index="0" allow="pedestrian" speed="13.89" length="53.79" width="3.00" shape="1201.97,570.47 1198.14,568.69 1189.35,564.63 1161.42,553.93">
        </lane>
        <lane id="143308546#15_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="53.79" shape="1203.27,567.66 1199.44,565.88 1190.56,561.77 1162.55,551.05">
        </lane>
        <lane id="143308546#15_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="53.79" shape="1204.62,564.75 1200.78,562.98 1191.81,558.82 1163.72,548.07">
        </lane>
    </edge>
    <edge id="143308546#3" from="cluster_1704693650_1866350919_38920778_671564358" to="945142252" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1444.02,728.82 1433.88,722.75 1409.49,708.13">
        <lane id="143308546#3_0" index="0" allow="pedestrian" speed="13.89" length="47.89" width="3.00" shape="1435.46,727.43 1432.24,725.49 1407.97,710.95">
        </lane>
        <lane id="143308546#3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="47.89" shape="1437.05,724.77 1433.83,722.84 1409.56,708.29">
        </lane>
        <lane id="143308546#3_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="47.89" shape="1438.70,722.02 1435.47,720.09 1411.21,705.55">
        </lane>
    </edge>
    <edge id="143308546#5" from="945142252" to="671564357" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1409.48,708.13 1352.43,673.62">
        <lane id="143308546#5_0" index="0" allow="pedestrian" speed="13.89" length="68.24" width="3.00" shape="1407.70,710.79 1355.62,679.29">
        </lane>
        <lane id="143308546#5_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="68.24" shape="1409.30,708.14 1357.22,676.64">
        </lane>
        <lane id="143308546#5_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="68.24" shape="1410.96,705.40 1358.88,673.90">
        </lane>
    </edge>
    <edge id="143308546#6" from="671564357" to="945141509" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1352.40,673.60 1334.53,662.04 1311.05,644.56">
        <lane id="143308546#6_0" index="0" allow="pedestrian" speed="13.89" length="52.05" width="3.00" shape="1344.20,672.10 1332.70,664.67 1309.26,647.22">
        </lane>
        <lane id="143308546#6_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="52.05" shape="1345.88,669.50 1334.47,662.12 1311.11,644.73">
        </lane>
        <lane id="143308546#6_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="52.05" shape="1347.62,666.81 1336.30,659.49 1313.02,642.16">
        </lane>
    </edge>
    <edge id="143308546#7" from="945141509" to="945141768" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1311.05,644.57 1273.29,616.73 1263.52,609.75 1260.46,607.57">
        <lane id="143308546#7_0" index="0" allow="pedestrian" speed="13.89" length="65.41" width="3.00" shape="1309.03,647.06 1271.41,619.32 1261.66,612.35 1258.72,610.26">
        </lane>
        <lane id="143308546#7_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="65.41" shape="1310.87,644.56 1273.23,616.81 1263.46,609.83 1260.52,607.73">
        </lane>
        <lane id="143308546#7_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="65.41" shape="1312.77,641.98 1275.11,614.22 1265.32,607.23 1262.37,605.13">
        </lane>
    </edge>
    <edge id="143308546#9" from="945141768" to="1560224004" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1260.45,607.56 1239.26,592.10">
        <lane id="143308546#9_0" index="0" allow="pedestrian" speed="13.89" length="29.10" width="3.00" shape="1258.45,610.06 1237.37,594.69">
        </lane>
        <lane id="143308546#9_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="29.10" shape="1260.28,607.56 1239.20,592.18">
        </lane>
        <lane id="143308546#9_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="29.10" shape="1262.16,604.97 1241.09,589.60">
        </lane>
    </edge>
    <edge id="143308552#1" from="cluster_2697454314_2697454315_3246050920_3246050921_38918157_493585795_567607201_57343487_945141958_945142201" to="cluster_2293276823_2293276824_2293276825_2293276826_2293276827_2697454316_30618470_36268429_493585805_493585807_493585811_493585812" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1642.97,881.22 1686.53,924.41 1693.49,931.30 1698.45,935.99 1702.22,939.96">
        <lane id="143308552#1_0" index="0" allow="pedestrian" speed="13.89" length="122.93" width="3.00" shape="1645.22,878.95 1688.78,922.14 1695.72,929.00 1700.71,933.72 1712.48,946.12">
        </lane>
        <lane id="143308552#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="122.93" shape="1643.04,881.15 1686.60,924.34 1693.56,931.23 1698.52,935.92 1710.23,948.25">
        </lane>
        <lane id="143308552#1_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="122.93" shape="1640.79,883.42 1684.35,926.61 1691.33,933.53 1696.26,938.19 1707.91,950.46">
        </lane>
    </edge>
    <edge id="143308587#0" from="cluster_1560223815_1560223847_301292612_56231397" to="cluster_1560223635_1560223686_1787023433_294169342" name="Wegedornstraße" priority="7" type="highway.secondary" spreadType="center" shape="1038.87,505.60 1040.65,495.68 1043.39,456.46 1046.23,439.87">
        <lane id="143308587#0_0" index="0" allow="pedestrian" speed="13.89" length="94.25" width="3.00" shape="1036.60,500.13 1037.47,495.28 1040.21,456.08 1045.88,422.95">
        </lane>
        <lane id="143308587#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="94.25" shape="1039.65,500.68 1040.55,495.67 1043.29,456.45 1049.01,423.05">
        </lane>
        <lane id="143308587#0_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="94.25" shape="1042.80,501.24 1043.73,496.06 1046.47,456.83 1052.24,423.15">
        </lane>
    </edge>
    <edge id="143308590#0" from="cluster_1560223635_1560223686_1787023433_294169342" to="cluster_1560223815_1560223847_301292612_56231397" name="Wegedornstraße" priority="7" type="highway.secondary" spreadType="center" shape="1049.18,439.83 1053.03,458.93 1053.81,482.98 1053.50,493.41 1053.38,497.41 1051.41,508.72">
        <lane id="143308590#0_0" index="0" allow="pedestrian" speed="13.89" length="94.75" width="3.00" shape="1049.06,423.05 1056.22,458.56 1057.01,482.98 1056.70,493.51 1056.57,497.73 1055.56,503.53">
        </lane>
        <lane id="143308590#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="94.75" shape="1045.88,422.95 1053.13,458.92 1053.91,482.98 1053.60,493.41 1053.48,497.42 1052.51,502.99">
        </lane>
        <lane id="143308590#0_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="94.75" shape="1042.59,422.85 1049.94,459.29 1050.71,482.98 1050.40,493.32 1050.29,497.10 1049.36,502.42">
        </lane>
    </edge>
    <edge id="147859766" from="cluster_1292264930_1311765040_1610131638_350553969_5546255285_5546255410" to="1560223783" name="Magnusstraße" priority="5" type="highway.unclassified" shape="1442.44,502.70 1445.90,498.52 1448.72,495.49 1461.87,479.61">
        <lane id="147859766_0" index="0" allow="pedestrian" speed="13.89" length="40.35" width="2.00" shape="1443.87,494.54 1445.56,492.72 1458.64,476.93">
        </lane>
        <lane id="147859766_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="40.35" shape="1445.88,496.20 1447.52,494.43 1460.64,478.59">
        </lane>
    </edge>
    <edge id="24733698#0" from="38919594" to="1560592828" name="Brook-Taylor-Straße" priority="5" type="highway.unclassified">
        <lane id="24733698#0_0" index="0" allow="pedestrian" speed="13.89" length="98.14" width="2.00" shape="1266.06,762.88 1324.05,698.89">
        </lane>
        <lane id="24733698#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="98.14" shape="1267.99,764.62 1325.97,700.63">
        </lane>
    </edge>
    <edge id="24733698#1" from="1560592828" to="671564357" name="Brook-Taylor-Straße" priority="5" type="highway.unclassified" shape="1331.94,696.43 1347.35,678.96 1349.01,677.09 1353.21,672.34">
        <lane id="24733698#1_0" index="0" allow="pedestrian" speed="13.89" length="32.14" width="2.00" shape="1333.65,688.14 1344.20,676.18 1344.39,675.96">
        </lane>
        <lane id="24733698#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="32.14" shape="1335.60,689.86 1346.15,677.90 1346.34,677.69">
        </lane>
    </edge>
    <edge id="257072322#1" from="cluster_1329311388_1560225086_3180391870_3180391875_4566425161" to="4004564326" name="Wilhelm-Hoff-Straße" priority="3" type="highway.living_street" spreadType="center" shape="965.69,995.73 1015.42,1039.00">
        <lane id="257072322#1_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="2.78" length="72.36" shape="965.31,995.40 1015.42,1039.00">
        </lane>
    </edge>
    <edge id="257072322#2" from="4004564326" to="1677246246" name="Wilhelm-Hoff-Straße" priority="3" type="highway.living_street" spreadType="center">
        <lane id="257072322#2_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="2.78" length="16.65" shape="1015.42,1039.00 1027.28,1050.52">
        </lane>
    </edge>
    <edge id="259433184#0" from="2648427257" to="cluster_1329311388_1560225086_3180391870_3180391875_4566425161" name="Wilhelm-Hoff-Straße" priority="3" type="highway.living_street" spreadType="center" shape="1018.59,1060.22 972.91,1017.18 961.60,1006.86">
        <lane id="259433184#0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="2.78" length="87.95" shape="1018.49,1060.13 972.91,1017.18 958.02,1003.59">
        </lane>
    </edge>
    <edge id="31050360#0" from="cluster_2697454314_2697454315_3246050920_3246050921_38918157_493585795_567607201_57343487_945141958_945142201" to="3246050922" name="Groß-Berliner Damm" priority="7" type="highway.secondary" shape="1620.06,889.35 1613.44,896.24 1610.01,899.81 1577.73,933.41">
        <lane id="31050360#0_0" index="0" allow="pedestrian" speed="13.89" length="71.08" width="3.00" shape="1618.05,898.23 1616.83,899.50 1613.40,903.07 1583.80,933.87">
        </lane>
        <lane id="31050360#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="71.08" shape="1615.81,896.08 1614.59,897.35 1611.16,900.92 1581.57,931.73">
        </lane>
    </edge>
    <edge id="318210377#0" from="3246050922" to="945142121" name="Groß-Berliner Damm" priority="7" type="highway.secondary">
        <lane id="318210377#0_0" index="0" allow="pedestrian" speed="13.89" length="6.05" width="3.00" shape="1578.90,939.35 1577.59,940.92">
        </lane>
        <lane id="318210377#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="6.05" shape="1576.52,937.37 1575.21,938.94">
        </lane>
    </edge>
    <edge id="318210377#1" from="945142121" to="cluster_1560225011_38918531" name="Groß-Berliner Damm" priority="7" type="highway.secondary" shape="1573.86,938.06 1570.92,941.19 1557.66,955.97 1550.72,963.62">
        <lane id="318210377#1_0" index="0" allow="pedestrian" speed="13.89" length="36.52" width="3.00" shape="1577.16,941.41 1574.38,944.37 1561.15,959.12 1558.67,961.85">
        </lane>
        <lane id="318210377#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="36.52" shape="1574.90,939.29 1572.10,942.27 1558.85,957.04 1556.37,959.77">
        </lane>
    </edge>
    <edge id="318210378#2" from="cluster_1560225011_38918531" to="5383645786" name="Groß-Berliner Damm" priority="7" type="highway.secondary" shape="1547.93,966.59 1524.12,992.46">
        <lane id="318210378#2_0" index="0" allow="pedestrian" speed="13.89" length="37.20" width="3.00" shape="1548.25,973.19 1527.68,995.53">
        </lane>
        <lane id="318210378#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="37.20" shape="1545.97,971.09 1525.40,993.43">
        </lane>
    </edge>
    <edge id="318210378#3" from="5383645786" to="38918537" name="Groß-Berliner Damm" priority="7" type="highway.secondary" shape="1524.12,992.46 1493.34,1025.88 1479.10,1042.91">
        <lane id="318210378#3_0" index="0" allow="pedestrian" speed="13.89" length="67.63" width="3.00" shape="1527.48,995.75 1496.87,1028.98 1487.18,1040.57">
        </lane>
        <lane id="318210378#3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="67.63" shape="1525.20,993.65 1494.54,1026.94 1484.80,1038.58">
        </lane>
    </edge>
    <edge id="318210378#4" from="38918537" to="671564383" name="Groß-Berliner Damm" priority="7" type="highway.secondary" shape="1479.10,1042.91 1464.20,1059.17 1412.40,1116.37">
        <lane id="318210378#4_0" index="0" allow="pedestrian" speed="13.89" length="99.22" width="3.00" shape="1478.02,1051.04 1467.67,1062.34 1415.88,1119.52">
        </lane>
        <lane id="318210378#4_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="99.22" shape="1475.73,1048.95 1465.38,1060.25 1413.59,1117.44">
        </lane>
    </edge>
    <edge id="412992929#0" from="cluster_38919770_5950267701_736234760" to="5543923854" name="Wilhelm-Hoff-Straße" priority="3" type="highway.living_street" spreadType="center" shape="1084.95,1119.74 1054.03,1092.01">
        <lane id="412992929#0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="2.78" length="45.24" shape="1079.50,1114.85 1054.03,1092.01">
        </lane>
    </edge>
    <edge id="412992929#1" from="5543923854" to="5950267704" name="Wilhelm-Hoff-Straße" priority="3" type="highway.living_street" spreadType="center">
        <lane id="412992929#1_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="2.78" length="4.45" shape="1054.03,1092.01 1050.72,1089.04">
        </lane>
    </edge>
    <edge id="412992929#2" from="5950267704" to="2648427257" name="Wilhelm-Hoff-Straße" priority="3" type="highway.living_street" spreadType="center">
        <lane id="412992929#2_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="2.78" length="43.16" shape="1050.72,1089.04 1018.69,1060.31">
        </lane>
    </edge>
    <edge id="412992935#0" from="1677246246" to="5950267526" name="Wilhelm-Hoff-Straße" priority="3" type="highway.living_street" spreadType="center">
        <lane id="412992935#0_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="2.78" length="6.13" shape="1027.46,1050.68 1031.80,1054.62">
        </lane>
    </edge>
    <edge id="412992935#1" from="5950267526" to="5950267703" name="Wilhelm-Hoff-Straße" priority="3" type="highway.living_street" spreadType="center" shape="1031.91,1054.72 1053.62,1074.50 1059.25,1079.80">
        <lane id="412992935#1_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="2.78" length="37.10" shape="1032.02,1054.82 1053.62,1074.50 1059.14,1079.70">
        </lane>
    </edge>
    <edge id="412992935#2" from="5950267703" to="cluster_38919770_5950267701_736234760" name="Wilhelm-Hoff-Straße" priority="3" type="highway.living_street" spreadType="center" shape="1059.25,1079.80 1092.45,1111.15">
        <lane id="412992935#2_0" index="0" disallow="tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="2.78" length="42.29" shape="1059.36,1079.90 1087.23,1106.22">
        </lane>
    </edge>
    <edge id="52081075#0" from="cluster_1704693650_1866350919_38920778_671564358" to="1560224389" name="Newtonstraße" priority="5" type="highway.unclassified" shape="1444.79,727.54 1438.53,734.40 1435.83,737.37 1404.99,771.21 1372.62,804.91">
        <lane id="52081075#0_0" index="0" allow="pedestrian" speed="13.89" length="114.97" width="2.00" shape="1441.91,736.93 1441.63,737.23 1438.93,740.20 1408.06,774.08 1375.75,807.72">
        </lane>
        <lane id="52081075#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="114.97" shape="1439.99,735.17 1439.71,735.48 1437.01,738.45 1406.16,772.30 1373.87,805.92">
        </lane>
    </edge>
    <edge id="52081075#10" from="5950267517" to="5639475545" name="Newtonstraße" priority="5" type="highway.unclassified">
        <lane id="52081075#10_0" index="0" allow="pedestrian" speed="13.89" length="10.75" width="2.00" shape="1119.76,1087.83 1112.66,1095.50">
        </lane>
        <lane id="52081075#10_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="10.75" shape="1117.85,1086.07 1110.76,1093.74">
        </lane>
    </edge>
    <edge id="52081075#11" from="5639475545" to="cluster_38919770_5950267701_736234760" name="Newtonstraße" priority="5" type="highway.unclassified" shape="1109.48,1092.76 1092.45,1111.15">
        <lane id="52081075#11_0" index="0" allow="pedestrian" speed="13.89" length="27.29" width="2.00" shape="1112.46,1095.72 1098.01,1111.33">
        </lane>
        <lane id="52081075#11_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="27.29" shape="1110.55,1093.96 1096.10,1109.56">
        </lane>
    </edge>
    <edge id="52081075#3" from="1560224389" to="1560224485" name="Newtonstraße" priority="5" type="highway.unclassified">
        <lane id="52081075#3_0" index="0" allow="pedestrian" speed="13.89" length="47.31" width="2.00" shape="1375.61,807.86 1347.25,838.58">
        </lane>
        <lane id="52081075#3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="47.31" shape="1373.70,806.10 1345.34,836.82">
        </lane>
    </edge>
    <edge id="52081075#4" from="1560224485" to="cluster_1560224635_270506136" name="Newtonstraße" priority="5" type="highway.unclassified" shape="1340.53,839.67 1306.27,875.61">
        <lane id="52081075#4_0" index="0" allow="pedestrian" speed="13.89" length="53.88" width="2.00" shape="1338.65,847.73 1312.05,875.63">
        </lane>
        <lane id="52081075#4_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="53.88" shape="1336.77,845.93 1310.17,873.84">
        </lane>
    </edge>
    <edge id="52081075#6" from="cluster_1560224635_270506136" to="846231357" name="Newtonstraße" priority="5" type="highway.unclassified" shape="1300.65,881.92 1235.35,954.27">
        <lane id="52081075#6_0" index="0" allow="pedestrian" speed="13.89" length="101.68" width="2.00" shape="1298.94,890.08 1238.57,956.98">
        </lane>
        <lane id="52081075#6_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="101.68" shape="1297.01,888.34 1236.64,955.23">
        </lane>
    </edge>
    <edge id="52081075#7" from="846231357" to="664166211" name="Newtonstraße" priority="5" type="highway.unclassified" shape="1235.35,954.27 1211.90,980.92 1206.57,986.37">
        <lane id="52081075#7_0" index="0" allow="pedestrian" speed="13.89" length="43.12" width="2.00" shape="1238.41,957.15 1214.98,983.78 1214.76,984.00">
        </lane>
        <lane id="52081075#7_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="43.12" shape="1236.45,955.44 1213.07,982.01 1212.90,982.18">
        </lane>
    </edge>
    <edge id="52081075#8" from="664166211" to="4566425139" name="Newtonstraße" priority="5" type="highway.unclassified" shape="1206.57,986.37 1201.18,992.58 1172.93,1023.50 1155.35,1042.72">
        <lane id="52081075#8_0" index="0" allow="pedestrian" speed="13.89" length="76.15" width="2.00" shape="1204.96,994.63 1204.32,995.37 1176.03,1026.33 1158.55,1045.44">
        </lane>
        <lane id="52081075#8_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="76.15" shape="1203.00,992.93 1202.37,993.64 1174.11,1024.58 1156.63,1043.69">
        </lane>
    </edge>
    <edge id="52081075#9" from="4566425139" to="5950267517" name="Newtonstraße" priority="5" type="highway.unclassified" shape="1155.35,1042.72 1146.46,1052.46 1122.40,1078.80 1116.78,1084.87">
        <lane id="52081075#9_0" index="0" allow="pedestrian" speed="13.89" length="57.13" width="2.00" shape="1158.35,1045.66 1149.56,1055.29 1125.50,1081.64 1119.96,1087.61">
        </lane>
        <lane id="52081075#9_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="57.13" shape="1156.43,1043.91 1147.64,1053.54 1123.58,1079.88 1118.06,1085.85">
        </lane>
    </edge>
    <edge id="670062902#2" from="cluster_56231598_56242441_945141732_945141877" to="846231372" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1151.90,547.68 1132.81,542.21 1104.96,535.20">
        <lane id="670062902#2_0" index="0" allow="pedestrian" speed="13.89" length="58.65" width="3.00" shape="1151.02,550.76 1131.98,545.30 1104.33,538.34">
        </lane>
        <lane id="670062902#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="58.65" shape="1151.87,547.78 1132.78,542.31 1105.09,535.33">
        </lane>
        <lane id="670062902#2_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="58.65" shape="1152.75,544.70 1133.62,539.22 1105.87,532.23">
        </lane>
    </edge>
    <edge id="670062902#3" from="846231372" to="cluster_1560223815_1560223847_301292612_56231397" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1104.97,535.20 1069.98,526.42 1060.69,523.97 1056.79,522.98 1046.88,520.35">
        <lane id="670062902#3_0" index="0" allow="pedestrian" speed="13.89" length="68.28" width="3.00" shape="1104.04,538.27 1069.18,529.52 1059.88,527.07 1055.99,526.08 1051.90,524.99">
        </lane>
        <lane id="670062902#3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="68.28" shape="1104.80,535.26 1069.96,526.52 1060.66,524.07 1056.76,523.08 1052.63,521.98">
        </lane>
        <lane id="670062902#3_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="68.28" shape="1105.57,532.16 1070.75,523.42 1061.47,520.97 1057.57,519.98 1053.39,518.87">
        </lane>
    </edge>
    <edge id="670062907#1" from="cluster_2697454314_2697454315_3246050920_3246050921_38918157_493585795_567607201_57343487_945141958_945142201" to="702256920" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1610.35,882.04 1595.76,866.72">
        <lane id="670062907#1_0" index="0" allow="pedestrian" speed="13.89" length="38.64" width="3.00" shape="1608.03,884.25 1593.62,869.11">
        </lane>
        <lane id="670062907#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="38.64" shape="1610.28,882.11 1595.86,866.97">
        </lane>
        <lane id="670062907#1_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="38.64" shape="1612.59,879.90 1598.18,864.76">
        </lane>
    </edge>
    <edge id="670062907#2" from="702256920" to="702256921" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1595.81,866.77 1588.82,860.05 1582.28,853.29">
        <lane id="670062907#2_0" index="0" allow="pedestrian" speed="13.89" length="21.69" width="3.00" shape="1593.41,868.90 1586.56,862.32 1580.11,855.65">
        </lane>
        <lane id="670062907#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="21.69" shape="1595.56,866.67 1588.75,860.12 1582.34,853.49">
        </lane>
        <lane id="670062907#2_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="21.69" shape="1597.78,864.36 1591.01,857.85 1584.64,851.27">
        </lane>
    </edge>
    <edge id="670062907#3" from="702256921" to="1560224497" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1582.31,853.33 1571.63,842.96">
        <lane id="670062907#3_0" index="0" allow="pedestrian" speed="13.89" length="17.57" width="3.00" shape="1579.95,855.49 1569.51,845.36">
        </lane>
        <lane id="670062907#3_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="17.57" shape="1582.11,853.27 1571.67,843.14">
        </lane>
        <lane id="670062907#3_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="17.57" shape="1584.33,850.98 1573.90,840.84">
        </lane>
    </edge>
    <edge id="670062907#4" from="1560224497" to="671564363" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1571.63,842.96 1531.90,804.04">
        <lane id="670062907#4_0" index="0" allow="pedestrian" speed="13.89" length="57.14" width="3.00" shape="1569.28,845.14 1534.46,811.03">
        </lane>
        <lane id="670062907#4_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="57.14" shape="1571.45,842.93 1536.63,808.81">
        </lane>
        <lane id="670062907#4_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="57.14" shape="1573.69,840.64 1538.87,806.53">
        </lane>
    </edge>
    <edge id="670062907#5" from="671564363" to="1560224385" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1531.87,804.01 1525.93,797.87">
        <lane id="670062907#5_0" index="0" allow="pedestrian" speed="13.89" length="10.08" width="3.00" shape="1525.04,801.55 1523.74,800.20">
        </lane>
        <lane id="670062907#5_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="10.08" shape="1527.27,799.40 1525.96,798.05">
        </lane>
        <lane id="670062907#5_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="10.08" shape="1529.57,797.17 1528.26,795.82">
        </lane>
    </edge>
    <edge id="670062907#6" from="1560224385" to="cluster_1704693650_1866350919_38920778_671564358" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1525.94,797.87 1519.36,791.17 1505.77,777.33 1490.79,762.71 1478.04,751.11 1471.41,746.30 1464.96,741.62 1456.92,736.71 1453.59,734.68 1444.01,728.82">
        <lane id="670062907#6_0" index="0" allow="pedestrian" speed="13.89" length="112.02" width="3.00" shape="1523.55,800.00 1517.08,793.41 1503.51,779.60 1488.60,765.04 1476.02,753.60 1469.53,748.89 1463.18,744.28 1455.25,739.44 1452.04,737.48">
        </lane>
        <lane id="670062907#6_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="112.02" shape="1525.76,797.83 1519.29,791.24 1505.70,777.40 1490.72,762.78 1477.98,751.19 1471.35,746.38 1464.90,741.70 1456.87,736.80 1453.60,734.81">
        </lane>
        <lane id="670062907#6_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="112.02" shape="1528.05,795.59 1521.57,789.00 1507.96,775.13 1492.92,760.45 1480.00,748.70 1473.23,743.79 1466.68,739.04 1458.54,734.06 1455.22,732.04">
        </lane>
    </edge>
    <edge id="670062908#1" from="1371616214" to="cluster_2697454314_2697454315_3246050920_3246050921_38918157_493585795_567607201_57343487_945141958_945142201" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1672.63,943.82 1638.89,910.21 1629.47,900.84 1625.95,897.32">
        <lane id="670062908#1_0" index="0" allow="pedestrian" speed="13.89" length="82.72" width="3.00" shape="1670.37,946.09 1636.63,912.48 1627.21,903.11 1624.23,900.12">
        </lane>
        <lane id="670062908#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="82.72" shape="1672.56,943.89 1638.82,910.28 1629.40,900.91 1626.41,897.92">
        </lane>
        <lane id="670062908#1_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="82.72" shape="1674.82,941.62 1641.08,908.01 1631.66,898.64 1628.66,895.65">
        </lane>
    </edge>
    <edge id="670062909#1" from="cluster_2293276823_2293276824_2293276825_2293276826_2293276827_2697454316_30618470_36268429_493585805_493585807_493585811_493585812" to="1371616214" name="Rudower Chaussee" priority="7" type="highway.secondary" spreadType="center" shape="1685.74,956.89 1680.83,951.99 1672.63,943.82">
        <lane id="670062909#1_0" index="0" allow="pedestrian" speed="13.89" length="42.71" width="3.00" shape="1691.21,966.87 1678.57,954.26 1670.37,946.09">
        </lane>
        <lane id="670062909#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="42.71" shape="1693.40,964.68 1680.76,952.06 1672.56,943.89">
        </lane>
        <lane id="670062909#1_2" index="2" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="42.71" shape="1695.66,962.41 1683.02,949.79 1674.82,941.62">
        </lane>
    </edge>
    <edge id="71028774#0" from="cluster_1560224191_1560224195_2697454310_443598395" to="1560224201" name="Carl-Scheele-Straße" priority="5" type="highway.unclassified" shape="1162.75,683.22 1077.13,685.79">
        <lane id="71028774#0_0" index="0" allow="pedestrian" speed="13.89" length="91.05" width="2.00" shape="1154.03,687.68 1077.38,689.98">
        </lane>
        <lane id="71028774#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="91.05" shape="1153.96,685.08 1077.31,687.39">
        </lane>
    </edge>
    <edge id="71028774#1" from="1560224201" to="38919841" name="Carl-Scheele-Straße" priority="5" type="highway.unclassified" shape="1077.13,685.79 1067.34,685.87 1056.12,683.28">
        <lane id="71028774#1_0" index="0" allow="pedestrian" speed="13.89" length="21.31" width="2.00" shape="1077.04,689.99 1066.88,690.07 1055.53,687.46">
        </lane>
        <lane id="71028774#1_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="21.31" shape="1077.02,687.39 1067.16,687.47 1056.12,684.92">
        </lane>
    </edge>
    <edge id="71028777#0" from="1560592828" to="cluster_3351106797_5383669310" name="Carl-Scheele-Straße" priority="5" type="highway.unclassified" shape="1331.94,696.43 1327.48,692.26 1316.45,681.94 1310.83,679.82 1283.38,680.48">
        <lane id="71028777#0_0" index="0" allow="pedestrian" speed="13.89" length="57.00" width="2.00" shape="1323.70,694.48 1314.19,685.58 1310.11,684.04 1283.48,684.68">
        </lane>
        <lane id="71028777#0_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="57.00" shape="1325.48,692.58 1315.59,683.33 1310.56,681.43 1283.42,682.08">
        </lane>
    </edge>
    <edge id="71028777#2" from="cluster_3351106797_5383669310" to="cluster_1560224191_1560224195_2697454310_443598395" name="Carl-Scheele-Straße" priority="5" type="highway.unclassified" shape="1278.74,680.59 1182.04,682.88 1173.68,683.07">
        <lane id="71028777#2_0" index="0" allow="pedestrian" speed="13.89" length="112.95" width="2.00" shape="1278.84,684.79 1182.55,687.07">
        </lane>
        <lane id="71028777#2_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship cable_car subway" speed="13.89" length="112.95" shape="1278.78,682.19 1182.49,684.47">
        </lane>
    </edge>

    <tlLogic id="GS_cluster_1560223815_1560223847_301292612_56231397" type="actuated" programID="0" offset="0">
        <phase duration="37" state="GGggggggrrrrrGrGGr" minDur="5" maxDur="50"/>
        <phase duration="5"  state="GGggggggrrrrrrrrrr"/>
        <phase duration="3"  state="yyyyyyyyrrrrrrrrrr"/>
        <phase duration="37" state="rrrrrrrrgGGgGrGGrG" minDur="5" maxDur="50"/>
        <phase duration="5"  state="rrrrrrrrgGGgrrrrrr"/>
        <phase duration="3"  state="rrrrrrrryyyyrrrrrr"/>
    </tlLogic>
    <tlLogic id="GS_cluster_1704693650_1866350919_38920778_671564358" type="actuated" programID="0" offset="0">
        <phase duration="22" state="gGGggrrrrgGGggrrrrGrGrrGr"/>
        <phase duration="5"  state="gGGggrrrrgGGggrrrrrrrrrrr"/>
        <phase duration="3"  state="yyyyyrrrryyyyyrrrrrrrrrrr"/>
        <phase duration="22" state="rrrrrrrrrrrrrrrrrrrGGrGGG"/>
        <phase duration="8"  state="rrrrrrrrrrrrrrrrrrrrrrrrr"/>
        <phase duration="22" state="rrrrrgGggrrrrrgGggGGrGGrG"/>
        <phase duration="5"  state="rrrrrgGggrrrrrgGggrrrrrrr"/>
        <phase duration="3"  state="rrrrryyyyrrrrryyyyrrrrrrr"/>
    </tlLogic>
    <tlLogic id="cluster_1560224191_1560224195_2697454310_443598395" type="actuated" programID="0" offset="0">
        <phase duration="22" state="rrrrgGggrrrrgGggGrGr"/>
        <phase duration="5"  state="rrrrgGggrrrrgGggrrrr"/>
        <phase duration="3"  state="rrrryyyyrrrryyyyrrrr"/>
        <phase duration="22" state="rrrrrrrrrrrrrrrrGrGr"/>
        <phase duration="8"  state="rrrrrrrrrrrrrrrrrrrr"/>
        <phase duration="22" state="gGggrrrrgGggrrrrrGrG"/>
        <phase duration="5"  state="gGggrrrrgGggrrrrrrrr"/>
        <phase duration="3"  state="yyyyrrrryyyyrrrrrrrr"/>
    </tlLogic>
    <tlLogic id="joinedS_0" type="actuated" programID="0" offset="0">
        <phase duration="22" state="GGrrrrgGGgrGGggGrGrGrr" minDur="5" maxDur="50"/>
        <phase duration="5"  state="GGrrrrgGGgrGGggrrrrrrr"/>
        <phase duration="3"  state="yyrrrryyyyryyyyrrrrrrr"/>
        <phase duration="22" state="GGGrrrrrrrGrrrrrGGGrGG" minDur="1" maxDur="50"/>
        <phase duration="5"  state="GGGrrrrrrrGrrrrrrrrrrr"/>
        <phase duration="3"  state="yyyrrrrrrryrrrrrrrrrrr"/>
        <phase duration="22" state="GGrggGrrrrrrrrrGGrGGGG" minDur="5" maxDur="50"/>
        <phase duration="5"  state="GGrggGrrrrrrrrrrrrrrrr"/>
        <phase duration="3"  state="yyryyyrrrrrrrrrrrrrrrr"/>
    </tlLogic>
    <tlLogic id="joinedS_1" type="actuated" programID="0" offset="0">
        <phase duration="13" state="rrrrrrrrrrrrrrrGGrrGGG"/>
        <phase duration="8"  state="rrrrrrrrrrrrrrrrrrrrrr"/>
        <phase duration="15" state="GGggrrrrrrrGGGGrrGGGGG"/>
        <phase duration="5"  state="GGggrrrrrrrrrrrrrrrrrr"/>
        <phase duration="3"  state="yyyyrrrrrrrrrrrrrrrrrr"/>
        <phase duration="15" state="rrrrggGrrrrGGGGGGGGGrG"/>
        <phase duration="5"  state="rrrrggGrrrrrrrrrrrrrrr"/>
        <phase duration="3"  state="rrrryyyrrrrrrrrrrrrrrr"/>
        <phase duration="15" state="rrrrrrrgGGgGGGGGGGGrGr"/>
        <phase duration="5"  state="rrrrrrrgGGgrrrrrrrrrrr"/>
        <phase duration="3"  state="rrrrrrryyyyrrrrrrrrrrr"/>
    </tlLogic>

    <junction id="1292264947" type="priority" x="1287.74" y="494.39" incLanes="142575688#7_0 142575688#7_1" intLanes="" shape="1287.74,494.39 1284.22,498.22 1287.74,494.39">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="1293775016" type="priority" x="1296.93" y="502.83" incLanes="142575688#6_0 142575688#6_1 -142575688#7_0 -142575688#7_1" intLanes="" shape="1293.66,506.88 1300.38,498.94 1293.32,506.58">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="1293775041" type="priority" x="1321.02" y="523.22" incLanes="142575688#5_0 142575688#5_1 -142575688#6_0 -142575688#6_1" intLanes="" shape="1317.73,527.25 1324.53,519.38 1324.27,519.16 1317.55,527.09">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="1293775053" type="priority" x="1346.55" y="545.27" incLanes="142575688#4_0 142575688#4_1 -142575688#5_0 -142575688#5_1" intLanes="" shape="1343.28,549.32 1350.05,541.42 1349.84,541.24 1343.04,549.11">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="1370020156" type="priority" x="1151.75" y="650.47" incLanes="-142575690#8_0 142575690#7_0 142575690#7_1" intLanes="" shape="1150.78,653.52 1153.69,645.64 1153.47,645.56 1150.46,653.40">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="1371616214" type="traffic_light" x="1673.69" y="942.76" incLanes="670062909#1_0 670062909#1_1 670062909#1_2" intLanes="" shape="1669.31,947.15 1675.95,940.49 1669.31,947.15">
        <request index="0" response="00" foes="00"/>
        <request index="1" response="00" foes="00"/>
    </junction>
    <junction id="1451168462" type="priority" x="1698.11" y="723.95" incLanes="142575656#5_0 142575656#5_1 -142575656#6_0 -142575656#6_1" intLanes="" shape="1694.59,727.78 1701.84,720.32 1701.62,720.11 1694.38,727.58">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="1472997321" type="priority" x="1022.18" y="666.63" incLanes="142575659#0_0 142575659#0_1 -142575659#1_0" intLanes="" shape="1020.02,671.36 1023.72,663.82 1023.59,663.76 1019.89,671.30">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="1523542379" type="priority" x="1550.77" y="792.10" incLanes="143308542#11_0 143308542#11_1 143308542#11_2" intLanes="" shape="1548.66,794.51 1555.19,787.75 1555.04,787.60 1548.40,794.25">
        <request index="0" response="00" foes="00"/>
        <request index="1" response="00" foes="00"/>
    </junction>
    <junction id="1560223783" type="priority" x="1461.87" y="479.61" incLanes="147859766_0 147859766_1" intLanes="" shape="1461.87,479.61 1457.86,476.29 1461.87,479.61">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="1560223884" type="priority" x="1476.29" y="530.66" incLanes="142575656#14_0 142575656#14_1 -142575656#15_0 -142575656#15_1" intLanes="" shape="1473.03,534.71 1479.77,526.79 1479.49,526.56 1472.87,534.58">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="1560223979" type="priority" x="1380.48" y="574.48" incLanes="142575688#3_0 142575688#3_1 -142575691#2_0 -142575691#2_1 -142575688#4_0 -142575688#4_1 142575691#1_0 142575691#1_1" intLanes="" shape="1382.66,583.13 1389.38,575.19 1389.16,572.39 1381.28,565.59 1378.46,565.80 1371.61,573.63 1371.86,576.66 1379.82,583.35">
        <request index="0"  response="0000000000100000" foes="1000010000100000"/>
        <request index="1"  response="0111000001100000" foes="0111110001100000"/>
        <request index="2"  response="0110001101100000" foes="0110001111100000"/>
        <request index="3"  response="0100001000010000" foes="0100001000010000"/>
        <request index="4"  response="0000000000000000" foes="0100001000001000"/>
        <request index="5"  response="0000000000000000" foes="1100011000000111"/>
        <request index="6"  response="0011000000000000" foes="0011111000000110"/>
        <request index="7"  response="0010000100000100" foes="0010000100000100"/>
        <request index="8"  response="0010000000000000" foes="0010000010000100"/>
        <request index="9"  response="0110000001110000" foes="0110000001111100"/>
        <request index="10" response="0110000001100011" foes="1110000001100011"/>
        <request index="11" response="0001000001000010" foes="0001000001000010"/>
        <request index="12" response="0000000000000000" foes="0000100001000010"/>
        <request index="13" response="0000000000000000" foes="0000011111000110"/>
        <request index="14" response="0000000000110000" foes="0000011000111110"/>
        <request index="15" response="0000010000100001" foes="0000010000100001"/>
    </junction>
    <junction id="1560224004" type="priority" x="1240.15" y="590.89" incLanes="143308546#9_0 143308546#9_1 143308546#9_2" intLanes="" shape="1236.49,595.90 1242.03,588.30 1232.84,581.49 1227.25,589.05 1226.98,590.21 1227.02,595.68">
        <request index="0" response="000" foes="000"/>
        <request index="1" response="000" foes="000"/>
        <request index="2" response="000" foes="000"/>
    </junction>
    <junction id="1560224022" type="priority" x="1556.06" y="599.19" incLanes="142575656#10_0 142575656#10_1 -142575656#11_0 -142575656#11_1 -142575674#0_0 -142575674#0_1" intLanes="" shape="1558.03,607.82 1564.88,599.99 1554.13,590.53 1547.23,598.31 1547.40,601.13 1555.18,608.02">
        <request index="0" response="000000000" foes="100010000"/>
        <request index="1" response="000000000" foes="011110000"/>
        <request index="2" response="010001000" foes="010001000"/>
        <request index="3" response="000000000" foes="010000100"/>
        <request index="4" response="000000011" foes="110000011"/>
        <request index="5" response="001000010" foes="001000010"/>
        <request index="6" response="000000010" foes="000100010"/>
        <request index="7" response="000011010" foes="000011110"/>
        <request index="8" response="000010001" foes="000010001"/>
    </junction>
    <junction id="1560224026" type="priority" x="1414.05" y="602.84" incLanes="142575688#1_0 142575688#1_1 -142575688#2_0 -142575688#2_1" intLanes="" shape="1410.79,606.90 1417.54,598.98 1417.29,598.77 1410.58,606.71">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="1560224076" type="priority" x="1329.15" y="634.47" incLanes="-142575691#0_0 -142575691#0_1 143308542#7_0 143308542#7_1 143308542#7_2" intLanes="" shape="1333.08,641.35 1338.66,633.79 1338.44,631.77 1330.63,624.91 1327.78,625.89 1322.33,633.55">
        <request index="0" response="11000" foes="11000"/>
        <request index="1" response="00100" foes="00100"/>
        <request index="2" response="00000" foes="00010"/>
        <request index="3" response="00000" foes="00001"/>
        <request index="4" response="00000" foes="00001"/>
    </junction>
    <junction id="1560224141" type="priority" x="1174.75" y="658.96" incLanes="142575690#8_0 142575690#8_1 142575693#4_0 142575693#4_1" intLanes="" shape="1179.19,653.48 1174.51,651.21 1170.87,651.99 1167.97,659.87 1168.91,662.33 1173.51,664.75">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="1560224152" type="priority" x="1170.53" y="666.99" incLanes="142575693#3_0 142575693#3_1" intLanes="" shape="1171.98,667.65 1167.38,665.22 1167.24,665.52 1171.93,667.77">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="1560224186" type="priority" x="1492.57" y="671.69" incLanes="142575674#2_0 142575674#2_1 -142575688#0_0 -142575688#0_1 -142575674#5_0 -142575674#5_1" intLanes="" shape="1501.27,669.64 1493.45,662.79 1490.64,662.96 1483.69,670.69 1484.05,673.71 1492.00,680.43">
        <request index="0" response="000000000" foes="100010000"/>
        <request index="1" response="011000000" foes="011110000"/>
        <request index="2" response="010001000" foes="010001000"/>
        <request index="3" response="010000000" foes="010000100"/>
        <request index="4" response="010000011" foes="110000011"/>
        <request index="5" response="001000010" foes="001000010"/>
        <request index="6" response="000000000" foes="000100010"/>
        <request index="7" response="000000000" foes="000011110"/>
        <request index="8" response="000010001" foes="000010001"/>
    </junction>
    <junction id="1560224201" type="priority" x="1077.13" y="685.79" incLanes="71028774#0_0 71028774#0_1 -71028774#1_0" intLanes="" shape="1077.41,690.98 1077.16,682.59 1076.98,682.59 1077.05,690.99">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="1560224207" type="priority" x="1655.16" y="682.25" incLanes="142575656#6_0 142575656#6_1 -142575704#2_0 -142575704#2_1 -142575656#7_0 -142575656#7_1 142575704#1_0 142575704#1_1" intLanes="" shape="1656.89,691.17 1664.13,683.71 1663.73,680.17 1655.79,673.45 1652.75,673.54 1646.15,681.58 1646.33,684.40 1654.13,691.28">
        <request index="0"  response="0000000000100000" foes="1000010000100000"/>
        <request index="1"  response="0111000001100000" foes="0111110001100000"/>
        <request index="2"  response="0110001101100000" foes="0110001111100000"/>
        <request index="3"  response="0100001000010000" foes="0100001000010000"/>
        <request index="4"  response="0000000000000000" foes="0100001000001000"/>
        <request index="5"  response="0000000000000000" foes="1100011000000111"/>
        <request index="6"  response="0011000000000000" foes="0011111000000110"/>
        <request index="7"  response="0010000100000100" foes="0010000100000100"/>
        <request index="8"  response="0010000000000000" foes="0010000010000100"/>
        <request index="9"  response="0110000001110000" foes="0110000001111100"/>
        <request index="10" response="0110000001100011" foes="1110000001100011"/>
        <request index="11" response="0001000001000010" foes="0001000001000010"/>
        <request index="12" response="0000000000000000" foes="0000100001000010"/>
        <request index="13" response="0000000000000000" foes="0000011111000110"/>
        <request index="14" response="0000000000110000" foes="0000011000111110"/>
        <request index="15" response="0000010000100001" foes="0000010000100001"/>
    </junction>
    <junction id="1560224319" type="priority" x="1129.33" y="773.39" incLanes="142575692#5_0 142575692#5_1" intLanes="" shape="1132.63,774.84 1127.96,772.55 1127.83,772.80 1132.48,775.12">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="1560224383" type="priority" x="1554.83" y="796.01" incLanes="-142575704#0_0 -142575704#0_1 143308542#13_0 143308542#13_1 143308542#13_2" intLanes="" shape="1557.08,802.76 1563.70,796.08 1563.98,793.50 1556.18,786.62 1554.11,786.70 1547.58,793.47">
        <request index="0" response="11000" foes="11000"/>
        <request index="1" response="00100" foes="00100"/>
        <request index="2" response="00000" foes="00010"/>
        <request index="3" response="00000" foes="00001"/>
        <request index="4" response="00000" foes="00001"/>
    </junction>
    <junction id="1560224385" type="priority" x="1527.01" y="796.82" incLanes="670062907#5_0 670062907#5_1 670062907#5_2" intLanes="" shape="1522.66,801.25 1529.41,794.71 1529.19,794.47 1522.48,801.05">
        <request index="0" response="00" foes="00"/>
        <request index="1" response="00" foes="00"/>
    </junction>
    <junction id="1560224386" type="priority" x="1102.78" y="805.86" incLanes="142575693#0_0 142575693#0_1" intLanes="" shape="1104.28,806.43 1099.60,804.17 1099.54,804.29 1104.13,806.73">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="1560224389" type="priority" x="1372.62" y="804.91" incLanes="52081075#0_0 52081075#0_1 -52081075#3_0 -52081075#3_1" intLanes="" shape="1376.47,808.41 1368.97,801.21 1368.70,801.49 1376.35,808.54">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="1560224444" type="priority" x="1002.06" y="833.41" incLanes="-143308521#7_0 -143308521#7_1 143308521#6_0 143308521#6_1" intLanes="" shape="999.92,838.15 1004.47,828.80 1004.26,828.70 999.60,837.99">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="1560224468" type="priority" x="1587.31" y="828.21" incLanes="143308542#14_0 143308542#14_1 143308542#14_2" intLanes="" shape="1585.05,830.49 1591.67,823.81 1585.05,830.49">
        <request index="0" response="00" foes="00"/>
        <request index="1" response="00" foes="00"/>
    </junction>
    <junction id="1560224485" type="priority" x="1340.53" y="839.67" incLanes="52081075#3_0 52081075#3_1 -142575689_0 -52081075#4_0 -52081075#4_1" intLanes="" shape="1347.98,839.26 1340.34,832.21 1337.56,832.28 1331.68,838.28 1331.85,841.24 1339.37,848.42">
        <request index="0" response="000000000" foes="100010000"/>
        <request index="1" response="011000000" foes="011110000"/>
        <request index="2" response="010001000" foes="010001000"/>
        <request index="3" response="010000000" foes="010000100"/>
        <request index="4" response="010000011" foes="110000011"/>
        <request index="5" response="001000010" foes="001000010"/>
        <request index="6" response="000000000" foes="000100010"/>
        <request index="7" response="000000000" foes="000011110"/>
        <request index="8" response="000010001" foes="000010001"/>
    </junction>
    <junction id="1560224497" type="priority" x="1572.68" y="841.88" incLanes="670062907#3_0 670062907#3_1 670062907#3_2" intLanes="" shape="1568.46,846.44 1575.01,839.69 1574.81,839.50 1568.23,846.21">
        <request index="0" response="00" foes="00"/>
        <request index="1" response="00" foes="00"/>
    </junction>
    <junction id="1560224501" type="priority" x="1605.19" y="845.94" incLanes="143308542#15_0 143308542#15_1 143308542#15_2" intLanes="" shape="1603.04,848.33 1609.65,841.65 1609.44,841.44 1602.82,848.11">
        <request index="0" response="00" foes="00"/>
        <request index="1" response="00" foes="00"/>
    </junction>
    <junction id="1560224850" type="right_before_left" x="1509.11" y="930.26" incLanes="142575701#2_0 -142575701#3_0" intLanes="" shape="1507.03,932.70 1511.40,928.02 1511.15,927.79 1506.86,932.54">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="1560592828" type="priority" x="1331.94" y="696.43" incLanes="-24733698#1_0 -24733698#1_1 -71028777#0_0 -71028777#0_1 24733698#0_0 24733698#0_1" intLanes="" shape="1340.70,694.36 1332.90,687.48 1330.12,687.61 1323.02,695.21 1323.31,698.21 1331.01,705.20">
        <request index="0" response="000000000" foes="100010000"/>
        <request index="1" response="011000000" foes="011110000"/>
        <request index="2" response="010001000" foes="010001000"/>
        <request index="3" response="010000000" foes="010000100"/>
        <request index="4" response="010000011" foes="110000011"/>
        <request index="5" response="001000010" foes="001000010"/>
        <request index="6" response="000000000" foes="000100010"/>
        <request index="7" response="000000000" foes="000011110"/>
        <request index="8" response="000010001" foes="000010001"/>
    </junction>
    <junction id="1568241390" type="priority" x="1566.97" y="497.14" incLanes="143308505#2_0 143308505#2_1" intLanes="" shape="1566.97,497.14 1563.01,493.77 1566.97,497.14">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="1568241433" type="priority" x="1538.93" y="530.05" incLanes="-143308505#1_0 -143308505#1_1 143308505#0_0 143308505#0_1" intLanes="" shape="1542.99,533.31 1535.07,526.56 1534.88,526.79 1542.79,533.54">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="1568241535" type="priority" x="1530.93" y="576.91" incLanes="142575656#11_0 142575656#11_1 -142575656#12_0 -142575656#12_1" intLanes="" shape="1527.58,580.89 1534.48,573.11 1534.17,572.84 1527.49,580.81">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="1568241558" type="priority" x="1008.51" y="602.63" incLanes="-142575690#6_0 142575690#5_0 142575690#5_1" intLanes="" shape="1007.92,605.78 1009.84,597.60 1009.52,597.53 1007.66,605.72">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="1568241573" type="priority" x="1583.97" y="623.03" incLanes="142575656#8_0 142575656#8_1 -142575656#9_0 -142575656#9_1" intLanes="" shape="1580.68,627.06 1587.45,619.17 1587.14,618.91 1580.60,626.99">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="1652675104" type="priority" x="1800.23" y="1188.27" incLanes="143308527#7_0 143308527#7_1" intLanes="" shape="1800.23,1188.27 1803.71,1184.41 1800.23,1188.27">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="1677246246" type="priority" x="1027.37" y="1050.60" incLanes="257072322#2_0" intLanes="" shape="1026.38,1051.87 1028.54,1049.50 1028.40,1049.37 1026.17,1051.66">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="1682009714" type="priority" x="1041.25" y="852.47" incLanes="-143308521#8_0 -143308521#8_1 143308521#7_0 143308521#7_1" intLanes="" shape="1039.10,857.21 1043.67,847.87 1043.39,847.73 1038.84,857.08">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="2127600832" type="priority" x="992.28" y="828.50" incLanes="-143308521#6_0 -143308521#6_1" intLanes="" shape="992.28,828.50 989.95,833.15 992.28,828.50">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="2531797968" type="priority" x="1405.64" y="595.73" incLanes="142575688#2_0 142575688#2_1 -142575688#3_0 -142575688#3_1" intLanes="" shape="1402.40,599.80 1409.11,591.86 1408.88,591.66 1402.17,599.61">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="2648427257" type="priority" x="1018.59" y="1060.22" incLanes="412992929#2_0" intLanes="" shape="1017.62,1061.50 1019.76,1059.12 1019.59,1058.96 1017.39,1061.29">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="2697454308" type="priority" x="1230.45" y="583.39" incLanes="143308546#11_0 143308546#11_1 143308546#11_2" intLanes="" shape="1226.71,588.34 1232.76,581.15 1232.09,580.63">
        <request index="0" response="00" foes="00"/>
        <request index="1" response="00" foes="00"/>
    </junction>
    <junction id="270931592" type="priority" x="1516.24" y="1077.24" incLanes="142575677#2_0 142575677#2_1 -142575677#3_0 -142575677#3_1" intLanes="" shape="1512.83,1081.17 1519.87,1073.51 1519.66,1073.32 1512.60,1080.96">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="283018933" type="priority" x="1092.43" y="627.76" incLanes="-142575690#7_0 142575690#6_0 142575690#6_1" intLanes="" shape="1091.43,630.80 1094.43,622.96 1094.15,622.85 1091.14,630.69">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="283719736" type="priority" x="1604.72" y="640.82" incLanes="142575656#7_0 142575656#7_1 -142575656#8_0 -142575656#8_1" intLanes="" shape="1601.53,644.93 1608.13,636.89 1608.00,636.78 1601.23,644.68">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="283720461" type="priority" x="1575.38" y="616.08" incLanes="142575656#9_0 142575656#9_1 -142575656#10_0 -142575656#10_1" intLanes="" shape="1572.20,620.20 1578.74,612.11 1571.87,619.92">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="283721348" type="priority" x="1550.87" y="605.05" incLanes="142575674#0_0 142575674#0_1 -142575674#1_0 -142575674#1_1" intLanes="" shape="1554.86,608.39 1547.08,601.49 1546.86,601.74 1554.69,608.59">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="287944371" type="priority" x="1588.98" y="998.94" incLanes="-143308527#2_0 -143308527#2_1 143308527#1_0 143308527#1_1" intLanes="" shape="1585.66,1002.94 1592.50,995.11 1592.41,995.03 1585.36,1002.67">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="294829881" type="priority" x="1451.51" y="634.76" incLanes="142575688#0_0 142575688#0_1 -142575688#1_0 -142575688#1_1" intLanes="" shape="1448.13,638.71 1455.09,630.98 1454.78,630.72 1448.04,638.63">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="3188106061" type="priority" x="1181.02" y="668.20" incLanes="142575692#0_0 142575692#0_1" intLanes="" shape="1184.32,669.66 1179.65,667.35 1179.52,667.62 1184.18,669.93">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="3246050922" type="priority" x="1577.73" y="933.41" incLanes="31050360#0_0 31050360#0_1 -318210377#0_0 -318210377#0_1" intLanes="" shape="1584.88,934.91 1573.63,924.10 1570.52,932.38 1580.05,940.31">
        <request index="0" response="000" foes="000"/>
        <request index="1" response="000" foes="000"/>
        <request index="2" response="000" foes="000"/>
    </junction>
    <junction id="3351100946" type="priority" x="1204.08" y="566.26" incLanes="143308546#14_0 143308546#14_1 143308546#14_2" intLanes="" shape="1201.61,571.96 1205.56,563.43 1205.29,563.30 1201.34,571.83">
        <request index="0" response="00" foes="00"/>
        <request index="1" response="00" foes="00"/>
    </junction>
    <junction id="345618782" type="priority" x="1653.26" y="1202.14" incLanes="-142575677#2_0 -142575677#2_1" intLanes="" shape="1653.26,1202.14 1656.94,1198.46 1653.26,1202.14">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="38918537" type="priority" x="1479.10" y="1042.91" incLanes="142575677#3_0 142575677#3_1 318210378#3_0 318210378#3_1 142575710#5_0 142575710#5_1 -318210378#4_0 -318210378#4_1" intLanes="" shape="1481.24,1051.97 1488.30,1044.33 1488.33,1041.53 1478.82,1033.58 1476.75,1033.72 1469.73,1041.40 1469.98,1043.68 1479.13,1052.06">
        <request index="0"  response="0000000000100000" foes="1000010000100000"/>
        <request index="1"  response="0111000001100000" foes="0111110001100000"/>
        <request index="2"  response="0110001101100000" foes="0110001111100000"/>
        <request index="3"  response="0100001000010000" foes="0100001000010000"/>
        <request index="4"  response="0000000000000000" foes="0100001000001000"/>
        <request index="5"  response="0000000000000000" foes="1100011000000111"/>
        <request index="6"  response="0011000000000000" foes="0011111000000110"/>
        <request index="7"  response="0010000100000100" foes="0010000100000100"/>
        <request index="8"  response="0010000000000000" foes="0010000010000100"/>
        <request index="9"  response="0110000001110000" foes="0110000001111100"/>
        <request index="10" response="0110000001100011" foes="1110000001100011"/>
        <request index="11" response="0001000001000010" foes="0001000001000010"/>
        <request index="12" response="0000000000000000" foes="0000100001000010"/>
        <request index="13" response="0000000000000000" foes="0000011111000110"/>
        <request index="14" response="0000000000110000" foes="0000011000111110"/>
        <request index="15" response="0000010000100001" foes="0000010000100001"/>
    </junction>
    <junction id="38919594" type="priority" x="1265.83" y="769.39" incLanes="142575689_0 142575689_1 -24733698#0_0 -24733698#0_1" intLanes="" shape="1267.34,778.00 1273.13,771.91 1273.03,769.19 1265.32,762.21">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="38919703" type="priority" x="1216.06" y="573.35" incLanes="143308546#12_0 143308546#12_1 143308546#12_2 142575693#5_0 142575693#5_1" intLanes="" shape="1216.07,580.92 1221.45,573.21 1214.30,568.40 1209.20,576.30 1209.46,579.31 1214.21,581.42">
        <request index="0" response="000" foes="100"/>
        <request index="1" response="000" foes="100"/>
        <request index="2" response="011" foes="011"/>
    </junction>
    <junction id="38919841" type="priority" x="1056.12" y="683.28" incLanes="71028774#1_0 71028774#1_1 -142575659#0_0" intLanes="" shape="1055.31,688.43 1057.20,680.24 1053.50,687.79">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="38919854" type="priority" x="938.86" y="625.71" incLanes="142575659#1_0 142575659#1_1" intLanes="" shape="938.86,625.71 936.57,630.38 938.86,625.71">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="38920751" type="priority" x="1207.65" y="567.92" incLanes="143308546#13_0 143308546#13_1 143308546#13_2" intLanes="" shape="1204.66,573.37 1209.76,565.47 1208.60,564.83">
        <request index="0" response="00" foes="00"/>
        <request index="1" response="00" foes="00"/>
    </junction>
    <junction id="4004564028" type="priority" x="1053.48" y="902.53" incLanes="142575686#0_0 142575686#0_1" intLanes="" shape="1056.17,904.93 1052.44,901.31 1052.20,901.55 1056.01,905.09">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="4004564033" type="priority" x="1120.18" y="908.61" incLanes="142575655#9_0 142575655#9_1 -142575655#10_0 -142575655#10_1" intLanes="" shape="1116.86,912.62 1123.72,904.80 1123.50,904.61 1116.63,912.41">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="4004564065" type="priority" x="1020.98" y="937.59" incLanes="142575686#2_0 142575686#2_1" intLanes="" shape="1023.72,939.93 1019.90,936.39 1019.70,936.61 1023.51,940.15">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="4004564092" type="priority" x="1011.10" y="948.24" incLanes="142575686#3_0 142575686#3_1" intLanes="" shape="1013.83,950.58 1010.02,947.05 1009.84,947.25 1013.62,950.82">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="4004564326" type="priority" x="1015.42" y="1039.00" incLanes="257072322#1_0" intLanes="" shape="1014.34,1040.18 1016.57,1037.88 1016.44,1037.76">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="443598344" type="priority" x="1233.58" y="586.03" incLanes="143308546#10_0 143308546#10_1 143308546#10_2" intLanes="" shape="1230.02,591.10 1235.61,583.55 1229.56,590.74">
        <request index="0" response="00" foes="00"/>
        <request index="1" response="00" foes="00"/>
    </junction>
    <junction id="4467680971" type="priority" x="1599.59" y="1008.21" incLanes="-143308527#3_0 -143308527#3_1 143308527#2_0 143308527#2_1" intLanes="" shape="1596.29,1012.23 1603.12,1004.38 1602.90,1004.20 1596.06,1012.03">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="4467680973" type="priority" x="1571.07" y="982.40" incLanes="-143308527#1_0 -143308527#1_1 143308527#0_0 143308527#0_1" intLanes="" shape="1567.65,986.32 1574.71,978.68 1574.49,978.48 1567.43,986.12">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="4566425139" type="priority" x="1155.35" y="1042.72" incLanes="52081075#8_0 52081075#8_1 -52081075#9_0 -52081075#9_1" intLanes="" shape="1159.29,1046.12 1151.61,1039.10 1151.41,1039.33 1159.09,1046.34">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="4566425157" type="priority" x="1342.78" y="1111.04" incLanes="-142575655#1_0 -142575655#1_1" intLanes="" shape="1342.78,1111.04 1346.30,1107.21 1342.78,1111.04">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="4931609738" type="priority" x="1349.12" y="611.75" incLanes="-142575691#1_0 -142575691#1_1 142575691#0_0 142575691#0_1" intLanes="" shape="1353.19,614.99 1345.23,608.30 1345.12,608.42 1352.93,615.29">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="5059158624" type="priority" x="1610.19" y="733.24" incLanes="-142575704#1_0 -142575704#1_1 142575704#0_0 142575704#0_1" intLanes="" shape="1614.09,736.68 1606.29,729.80 1614.09,736.68">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="5379032869" type="priority" x="1631.79" y="1036.67" incLanes="-143308527#6_0 -143308527#6_1 143308527#5_0 143308527#5_1" intLanes="" shape="1628.35,1040.57 1635.23,1032.77 1628.35,1040.57">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="5383645779" type="priority" x="1413.82" y="983.69" incLanes="-142575710#3_0 -142575710#3_1 142575710#2_0 142575710#2_1" intLanes="" shape="1410.46,987.66 1417.40,979.92 1417.18,979.71 1410.24,987.47">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="5383645781" type="priority" x="1441.69" y="899.96" incLanes="-143308493#1_0 -143308493#1_1 143308493#0_0 143308493#0_1" intLanes="" shape="1445.57,903.43 1438.02,896.27 1437.81,896.49 1445.36,903.65">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="5383645783" type="priority" x="1451.51" y="1017.70" incLanes="-142575710#5_0 -142575710#5_1 142575710#4_0 142575710#4_1" intLanes="" shape="1448.11,1021.64 1455.13,1013.96 1454.90,1013.76 1447.89,1021.44">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="5383645786" type="priority" x="1524.12" y="992.46" incLanes="318210378#2_0 318210378#2_1 -318210378#3_0 -318210378#3_1" intLanes="" shape="1528.78,996.55 1519.66,988.15 1519.46,988.37 1528.58,996.77">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="5478343755" type="priority" x="1042.35" y="914.53" incLanes="142575686#1_0 142575686#1_1" intLanes="" shape="1045.09,916.87 1041.28,913.33 1041.07,913.55 1044.89,917.09">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="5478343756" type="priority" x="1034.81" y="907.94" incLanes="142575685#0_0 142575685#0_1" intLanes="" shape="1036.11,908.90 1032.23,905.43 1032.03,905.66 1035.91,909.13">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="5543923854" type="priority" x="1054.03" y="1092.01" incLanes="412992929#0_0" intLanes="" shape="1052.96,1093.20 1055.10,1090.82 1052.96,1093.20">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="5579116840" type="priority" x="1706.25" y="621.89" incLanes="142575704#2_0 142575704#2_1" intLanes="" shape="1706.25,621.89 1702.28,618.53 1706.25,621.89">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="5579116901" type="priority" x="1550.11" y="516.93" incLanes="-143308505#2_0 -143308505#2_1 143308505#1_0 143308505#1_1" intLanes="" shape="1554.07,520.30 1546.15,513.56 1554.07,520.30">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="5639475545" type="priority" x="1109.48" y="1092.76" incLanes="52081075#10_0 52081075#10_1 -52081075#11_0 -52081075#11_1" intLanes="" shape="1113.40,1096.18 1105.76,1089.12 1105.56,1089.34 1113.19,1096.40">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="5750123851" type="priority" x="1511.94" y="649.56" incLanes="142575674#1_0 142575674#1_1 -142575674#2_0 -142575674#2_1" intLanes="" shape="1515.95,652.87 1508.12,646.02 1507.93,646.25 1515.75,653.10">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="581795665" type="priority" x="1437.08" y="1004.53" incLanes="-142575710#4_0 -142575710#4_1 142575710#3_0 142575710#3_1" intLanes="" shape="1433.68,1008.47 1440.69,1000.79 1440.44,1000.56 1433.50,1008.30">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="5950267517" type="priority" x="1116.78" y="1084.87" incLanes="52081075#9_0 52081075#9_1 -52081075#10_0 -52081075#10_1" intLanes="" shape="1120.70,1088.29 1113.07,1081.23 1112.86,1081.45 1120.50,1088.51">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="5950267526" type="priority" x="1031.91" y="1054.72" incLanes="412992935#0_0" intLanes="" shape="1030.94,1056.00 1033.10,1053.64 1032.87,1053.43 1030.72,1055.80">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="5950267527" type="priority" x="1144.83" y="930.38" incLanes="142575655#7_0 142575655#7_1 -142575655#8_0 -142575655#8_1" intLanes="" shape="1141.44,934.33 1148.44,926.63 1148.21,926.43 1141.22,934.13">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="5950267703" type="priority" x="1059.25" y="1079.80" incLanes="412992935#1_0" intLanes="" shape="1058.26,1081.07 1060.46,1078.74 1060.24,1078.53 1058.04,1080.86">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="5950267704" type="priority" x="1050.72" y="1089.04" incLanes="412992929#1_0" intLanes="" shape="1049.65,1090.23 1051.79,1087.85 1049.65,1090.23">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="664166186" type="priority" x="992.61" y="961.82" incLanes="142575686#4_0 142575686#4_1" intLanes="" shape="995.63,964.78 994.38,959.73 989.19,959.32">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="664166202" type="priority" x="1140.83" y="926.75" incLanes="142575655#8_0 142575655#8_1 -142575655#9_0 -142575655#9_1" intLanes="" shape="1137.44,930.70 1144.43,923.00 1144.15,922.75 1137.29,930.56">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="664166211" type="priority" x="1206.57" y="986.37" incLanes="142575655#6_0 142575655#6_1 52081075#7_0 52081075#7_1 -142575655#7_0 -142575655#7_1 -52081075#8_0 -52081075#8_1" intLanes="" shape="1208.61,995.20 1215.56,987.47 1215.48,984.70 1208.04,977.43 1204.69,977.74 1197.78,985.51 1197.86,988.47 1205.72,995.29">
        <request index="0"  response="0000000000000000" foes="1000010000100000"/>
        <request index="1"  response="0000000000000000" foes="0111110001100000"/>
        <request index="2"  response="0000001100000000" foes="0110001111100000"/>
        <request index="3"  response="0100001000010000" foes="0100001000010000"/>
        <request index="4"  response="0000001000000000" foes="0100001000001000"/>
        <request index="5"  response="0000011000000111" foes="1100011000000111"/>
        <request index="6"  response="0011011000000110" foes="0011111000000110"/>
        <request index="7"  response="0010000100000100" foes="0010000100000100"/>
        <request index="8"  response="0000000000000000" foes="0010000010000100"/>
        <request index="9"  response="0000000000000000" foes="0110000001111100"/>
        <request index="10" response="0000000000000011" foes="1110000001100011"/>
        <request index="11" response="0001000001000010" foes="0001000001000010"/>
        <request index="12" response="0000000000000010" foes="0000100001000010"/>
        <request index="13" response="0000011100000110" foes="0000011111000110"/>
        <request index="14" response="0000011000110110" foes="0000011000111110"/>
        <request index="15" response="0000010000100001" foes="0000010000100001"/>
    </junction>
    <junction id="671564318" type="priority" x="1211.58" y="558.80" incLanes="143308542#3_0 143308542#3_1 143308542#3_2" intLanes="" shape="1210.20,561.70 1214.35,553.26 1213.84,553.03">
        <request index="0" response="00" foes="00"/>
        <request index="1" response="00" foes="00"/>
    </junction>
    <junction id="671564357" type="priority" x="1353.21" y="672.34" incLanes="143308546#5_0 143308546#5_1 143308546#5_2 24733698#1_0 24733698#1_1" intLanes="" shape="1354.84,680.57 1359.71,672.53 1348.49,665.47 1343.38,673.36 1343.65,675.30 1351.44,682.19">
        <request index="0" response="00000" foes="10000"/>
        <request index="1" response="00000" foes="01000"/>
        <request index="2" response="00000" foes="01000"/>
        <request index="3" response="00110" foes="00110"/>
        <request index="4" response="00001" foes="00001"/>
    </junction>
    <junction id="671564363" type="priority" x="1532.95" y="802.97" incLanes="670062907#4_0 670062907#4_1 670062907#4_2 143308493#3_0 143308493#3_1" intLanes="" shape="1533.41,812.10 1539.99,805.38 1530.72,796.06 1523.96,802.59 1523.84,804.86 1531.29,812.12">
        <request index="0" response="00000" foes="10000"/>
        <request index="1" response="00000" foes="01000"/>
        <request index="2" response="00000" foes="01000"/>
        <request index="3" response="00110" foes="00110"/>
        <request index="4" response="00001" foes="00001"/>
    </junction>
    <junction id="671564381" type="priority" x="1332.35" y="1042.60" incLanes="142575687#0_0 142575687#0_1 -142575687#1_0 -142575687#1_1" intLanes="" shape="1336.30,1045.99 1328.60,1039.00 1328.35,1039.27 1336.16,1046.14">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="671564383" type="priority" x="1412.40" y="1116.37" incLanes="318210378#4_0 318210378#4_1" intLanes="" shape="1412.40,1116.37 1417.00,1120.53 1412.40,1116.37">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="671564384" type="priority" x="1457.33" y="883.48" incLanes="142575701#3_0 -143308493#2_0 -143308493#2_1 143308493#1_0 143308493#1_1" intLanes="" shape="1460.55,890.70 1464.84,885.96 1464.72,883.15 1457.08,876.09 1450.07,883.58 1457.61,890.74">
        <request index="0" response="000010000" foes="100010000"/>
        <request index="1" response="011010000" foes="011110000"/>
        <request index="2" response="010001000" foes="010001000"/>
        <request index="3" response="000000000" foes="010000100"/>
        <request index="4" response="000000000" foes="110000011"/>
        <request index="5" response="001000010" foes="001000010"/>
        <request index="6" response="000000000" foes="000100010"/>
        <request index="7" response="000011000" foes="000011110"/>
        <request index="8" response="000010001" foes="000010001"/>
    </junction>
    <junction id="671564408" type="priority" x="1657.21" y="1059.06" incLanes="-448097237_0 -448097237_1 143308527#6_0 143308527#6_1" intLanes="" shape="1653.80,1062.99 1660.83,1055.32 1660.54,1055.07 1653.67,1062.87">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="702256920" type="priority" x="1596.85" y="865.68" incLanes="670062907#1_0 670062907#1_1 670062907#1_2" intLanes="" shape="1592.53,870.14 1599.34,863.66 1598.89,863.21 1592.37,869.98">
        <request index="0" response="00" foes="00"/>
        <request index="1" response="00" foes="00"/>
    </junction>
    <junction id="702256921" type="priority" x="1583.35" y="852.25" incLanes="670062907#2_0 670062907#2_1 670062907#2_2" intLanes="" shape="1579.03,856.69 1585.79,850.16 1585.45,849.83 1578.90,856.57">
        <request index="0" response="00" foes="00"/>
        <request index="1" response="00" foes="00"/>
    </junction>
    <junction id="702256926" type="priority" x="1508.83" y="827.71" incLanes="-143308493#3_0 -143308493#3_1 143308493#2_0 143308493#2_1" intLanes="" shape="1512.65,831.25 1505.20,823.99 1504.92,824.28 1512.56,831.33">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="833045584" type="priority" x="1229.78" y="1007.33" incLanes="142575655#5_0 142575655#5_1 -142575655#6_0 -142575655#6_1" intLanes="" shape="1226.38,1011.27 1233.40,1003.59 1233.16,1003.37 1226.18,1011.09">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="833046588" type="priority" x="1249.00" y="1024.90" incLanes="142575655#4_0 142575655#4_1 -142575655#5_0 -142575655#5_1" intLanes="" shape="1245.59,1028.83 1252.63,1021.17 1252.40,1020.96 1245.38,1028.64">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="837749839" type="priority" x="1134.06" y="741.28" incLanes="142575693#1_0 142575693#1_1" intLanes="" shape="1135.56,741.85 1130.90,739.55 1130.76,739.83 1135.44,742.10">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="846231357" type="priority" x="1235.35" y="954.27" incLanes="52081075#6_0 52081075#6_1 -52081075#7_0 -52081075#7_1" intLanes="" shape="1239.31,957.65 1231.59,950.68 1231.35,950.94 1239.16,957.81">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="846231372" type="priority" x="1105.33" y="533.75" incLanes="670062902#2_0 670062902#2_1 670062902#2_2" intLanes="" shape="1103.96,539.80 1106.26,530.68 1105.96,530.60 1103.68,539.72">
        <request index="0" response="00" foes="00"/>
        <request index="1" response="00" foes="00"/>
    </junction>
    <junction id="945141509" type="priority" x="1311.94" y="643.36" incLanes="143308546#6_0 143308546#6_1 143308546#6_2" intLanes="" shape="1308.37,648.42 1313.98,640.88 1313.72,640.70 1308.14,648.26">
        <request index="0" response="00" foes="00"/>
        <request index="1" response="00" foes="00"/>
    </junction>
    <junction id="945141561" type="priority" x="1323.07" y="630.15" incLanes="143308542#6_0 143308542#6_1 143308542#6_2" intLanes="" shape="1321.34,632.85 1326.79,625.19 1326.66,625.08 1321.04,632.62">
        <request index="0" response="00" foes="00"/>
        <request index="1" response="00" foes="00"/>
    </junction>
    <junction id="945141768" type="priority" x="1261.34" y="606.35" incLanes="143308546#7_0 143308546#7_1 143308546#7_2" intLanes="" shape="1257.85,611.48 1263.30,603.82 1263.11,603.68 1257.57,611.27">
        <request index="0" response="00" foes="00"/>
        <request index="1" response="00" foes="00"/>
    </junction>
    <junction id="945142121" type="priority" x="1573.86" y="938.06" incLanes="318210377#0_0 318210377#0_1 -318210378#0_0 -318210378#0_1" intLanes="" shape="1578.74,941.88 1569.21,933.95 1578.25,942.44">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="945142211" type="priority" x="1271.84" y="592.63" incLanes="143308542#4_0 143308542#4_1 143308542#4_2" intLanes="" shape="1270.14,595.35 1275.57,587.68 1275.07,587.34 1269.96,595.23">
        <request index="0" response="00" foes="00"/>
        <request index="1" response="00" foes="00"/>
    </junction>
    <junction id="945142252" type="priority" x="1410.26" y="706.84" incLanes="143308546#3_0 143308546#3_1 143308546#3_2" intLanes="" shape="1407.20,712.24 1412.03,704.17 1411.79,704.03 1406.92,712.08">
        <request index="0" response="00" foes="00"/>
        <request index="1" response="00" foes="00"/>
    </junction>
    <junction id="cluster_1292264930_1311765040_1610131638_350553969_5546255285_5546255410" type="priority" x="1433.78" y="508.35" incLanes="142575656#15_0 142575656#15_1 -147859765#0_0 -147859765#0_1 142575691#2_0 142575691#2_1" intLanes="" shape="1444.68,511.30 1451.31,503.28 1451.12,500.54 1443.10,493.90 1419.75,520.93 1427.63,527.71">
        <request index="0" response="000010000" foes="100010000"/>
        <request index="1" response="011010000" foes="011110000"/>
        <request index="2" response="010001000" foes="010001000"/>
        <request index="3" response="000000000" foes="010000100"/>
        <request index="4" response="000000000" foes="110000011"/>
        <request index="5" response="001000010" foes="001000010"/>
        <request index="6" response="000000000" foes="000100010"/>
        <request index="7" response="000011000" foes="000011110"/>
        <request index="8" response="000010001" foes="000010001"/>
    </junction>
    <junction id="cluster_1329311388_1560225086_3180391870_3180391875_4566425161" type="priority" x="961.41" y="999.88" incLanes="259433184#0_0" intLanes="" shape="964.26,996.61 966.36,994.19 956.94,1004.78 959.10,1002.41">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="cluster_1371616222_1568241856" type="priority" x="1606.38" y="1014.21" incLanes="-143308527#5_0 -143308527#5_1 143308527#3_0 143308527#3_1" intLanes="" shape="1604.82,1019.84 1611.70,1012.04 1607.91,1008.56 1601.09,1016.40">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="cluster_1560223635_1560223686_1787023433_294169342" type="priority" x="1045.80" y="421.82" incLanes="143308587#0_0 143308587#0_1 143308587#0_2" intLanes="" shape="1040.95,422.80 1050.17,420.94 1044.59,421.61 1053.85,423.20">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="cluster_1560223815_1560223847_301292612_56231397" type="traffic_light" x="1043.82" y="512.42" incLanes="670062902#3_0 670062902#3_1 670062902#3_2 143308590#0_0 143308590#0_1 143308590#0_2" intLanes="" shape="1051.55,526.45 1057.04,503.80 1035.12,499.87">
        <request index="0" response="00000" foes="10000"/>
        <request index="1" response="01100" foes="01100"/>
        <request index="2" response="00000" foes="00010"/>
        <request index="3" response="00000" foes="00010"/>
        <request index="4" response="00001" foes="00001"/>
    </junction>
    <junction id="cluster_1560223947_2399724246" type="priority" x="1510.65" y="559.91" incLanes="142575656#12_0 142575656#12_1 -143308505#0_0 -143308505#0_1 -142575656#14_0 -142575656#14_1" intLanes="" shape="1514.48,569.92 1521.16,561.95 1520.92,559.14 1513.01,552.39 1510.15,552.66 1503.41,560.58">
        <request index="0" response="000000000" foes="100010000"/>
        <request index="1" response="011000000" foes="011110000"/>
        <request index="2" response="010001000" foes="010001000"/>
        <request index="3" response="010000000" foes="010000100"/>
        <request index="4" response="010000011" foes="110000011"/>
        <request index="5" response="001000010" foes="001000010"/>
        <request index="6" response="000000000" foes="000100010"/>
        <request index="7" response="000000000" foes="000011110"/>
        <request index="8" response="000010001" foes="000010001"/>
    </junction>
    <junction id="cluster_1560224191_1560224195_2697454310_443598395" type="traffic_light" x="1168.14" y="683.15" incLanes="71028777#2_0 71028777#2_1 142575692#2_0 142575692#2_1 -71028774#0_0 142575693#2_0 142575693#2_1" intLanes="" shape="1182.57,688.07 1182.33,677.67 1181.22,675.92 1165.80,668.53 1153.81,680.29 1154.06,688.68 1155.18,690.42 1170.41,697.90">
        <request index="0"  response="0000000000100000" foes="1000010000100000"/>
        <request index="1"  response="0111000001100000" foes="0111110001100000"/>
        <request index="2"  response="0110001101100000" foes="0110001111100000"/>
        <request index="3"  response="0100001000010000" foes="0100001000010000"/>
        <request index="4"  response="0000000000000000" foes="0100001000001000"/>
        <request index="5"  response="0000000000000000" foes="1100011000000111"/>
        <request index="6"  response="0011000000000000" foes="0011111000000110"/>
        <request index="7"  response="0010000100000100" foes="0010000100000100"/>
        <request index="8"  response="0010000000000000" foes="0010000010000100"/>
        <request index="9"  response="0110000001110000" foes="0110000001111100"/>
        <request index="10" response="0110000001100011" foes="1110000001100011"/>
        <request index="11" response="0001000001000010" foes="0001000001000010"/>
        <request index="12" response="0000000000000000" foes="0000100001000010"/>
        <request index="13" response="0000000000000000" foes="0000011111000110"/>
        <request index="14" response="0000000000110000" foes="0000011000111110"/>
        <request index="15" response="0000010000100001" foes="0000010000100001"/>
    </junction>
    <junction id="cluster_1560224280_499495781" type="priority" x="1715.80" y="741.17" incLanes="-142575656#5_0 -142575656#5_1" intLanes="" shape="1715.82,741.15 1719.44,737.42 1715.82,741.15">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="cluster_1560224281_2471305128" type="priority" x="1141.71" y="748.15" incLanes="142575692#3_0 142575692#3_1" intLanes="" shape="1145.87,747.86 1141.21,745.56 1139.35,749.34 1144.01,751.62">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="cluster_1560224635_270506136" type="priority" x="1303.46" y="878.77" incLanes="-142575710#0_0 -142575710#0_1 52081075#4_0 52081075#4_1 -52081075#6_0 -52081075#6_1" intLanes="" shape="1302.51,890.60 1309.48,882.88 1312.78,876.32 1305.25,869.14 1291.97,883.78 1299.69,890.75">
        <request index="0" response="000010000" foes="100010000"/>
        <request index="1" response="011010000" foes="011110000"/>
        <request index="2" response="010001000" foes="010001000"/>
        <request index="3" response="000000000" foes="010000100"/>
        <request index="4" response="000000000" foes="110000011"/>
        <request index="5" response="001000010" foes="001000010"/>
        <request index="6" response="000000000" foes="000100010"/>
        <request index="7" response="000011000" foes="000011110"/>
        <request index="8" response="000010001" foes="000010001"/>
    </junction>
    <junction id="cluster_1560225008_671564380" type="priority" x="1392.12" y="964.36" incLanes="-142575710#2_0 -142575710#2_1 -143308493#0_0 -143308493#0_1 142575710#0_0 142575710#0_1 -142575687#0_0 -142575687#0_1" intLanes="" shape="1400.23,978.51 1407.17,970.76 1394.79,957.01 1387.24,949.85 1384.11,950.25 1377.14,957.97 1389.53,971.85 1397.24,978.84">
        <request index="0"  response="0000000000100000" foes="1000010000100000"/>
        <request index="1"  response="0111000001100000" foes="0111110001100000"/>
        <request index="2"  response="0110001101100000" foes="0110001111100000"/>
        <request index="3"  response="0100001000010000" foes="0100001000010000"/>
        <request index="4"  response="0000000000000000" foes="0100001000001000"/>
        <request index="5"  response="0000000000000000" foes="1100011000000111"/>
        <request index="6"  response="0011000000000000" foes="0011111000000110"/>
        <request index="7"  response="0010000100000100" foes="0010000100000100"/>
        <request index="8"  response="0010000000000000" foes="0010000010000100"/>
        <request index="9"  response="0110000001110000" foes="0110000001111100"/>
        <request index="10" response="0110000001100011" foes="1110000001100011"/>
        <request index="11" response="0001000001000010" foes="0001000001000010"/>
        <request index="12" response="0000000000000000" foes="0000100001000010"/>
        <request index="13" response="0000000000000000" foes="0000011111000110"/>
        <request index="14" response="0000000000110000" foes="0000011000111110"/>
        <request index="15" response="0000010000100001" foes="0000010000100001"/>
    </junction>
    <junction id="cluster_1560225011_38918531" type="priority" x="1549.33" y="965.11" incLanes="-143308527#0_0 -143308527#0_1 318210377#1_0 318210377#1_1 -142575701#0_0 -318210378#2_0 -318210378#2_1" intLanes="" shape="1552.83,972.64 1559.88,965.00 1559.78,962.86 1550.59,954.53 1544.52,959.00 1540.14,963.66 1540.23,965.80 1549.35,974.20">
        <request index="0"  response="0000000000100000" foes="1000010000100000"/>
        <request index="1"  response="0111000001100000" foes="0111110001100000"/>
        <request index="2"  response="0110001101100000" foes="0110001111100000"/>
        <request index="3"  response="0100001000010000" foes="0100001000010000"/>
        <request index="4"  response="0000000000000000" foes="0100001000001000"/>
        <request index="5"  response="0000000000000000" foes="1100011000000111"/>
        <request index="6"  response="0011000000000000" foes="0011111000000110"/>
        <request index="7"  response="0010000100000100" foes="0010000100000100"/>
        <request index="8"  response="0010000000000000" foes="0010000010000100"/>
        <request index="9"  response="0110000001110000" foes="0110000001111100"/>
        <request index="10" response="0110000001100011" foes="1110000001100011"/>
        <request index="11" response="0001000001000010" foes="0001000001000010"/>
        <request index="12" response="0000000000000000" foes="0000100001000010"/>
        <request index="13" response="0000000000000000" foes="0000011111000110"/>
        <request index="14" response="0000000000110000" foes="0000011000111110"/>
        <request index="15" response="0000010000100001" foes="0000010000100001"/>
    </junction>
    <junction id="cluster_1568241533_283018932_607638014" type="priority" x="972.21" y="592.00" incLanes="-142575690#5_0" intLanes="" shape="971.69,594.28 970.99,597.40 971.69,594.28">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="cluster_1704693650_1866350919_38920778_671564358" type="traffic_light" x="1450.87" y="720.69" incLanes="670062907#6_0 670062907#6_1 670062907#6_2 142575674#3_0 142575674#3_1 143308542#8_0 143308542#8_1 143308542#8_2 -52081075#2_0 -52081075#2_1" intLanes="" shape="1451.28,738.78 1466.37,713.02 1466.04,711.12 1458.10,704.41 1449.73,703.60 1434.69,728.71 1434.97,730.59 1442.65,737.60">
        <request index="0"  response="000000000000000000" foes="100001000001000000"/>
        <request index="1"  response="000000000000000000" foes="011111000011000000"/>
        <request index="2"  response="000000000000000000" foes="011111000011000000"/>
        <request index="3"  response="000000111000000000" foes="011000111111000000"/>
        <request index="4"  response="010000110000000000" foes="010000110000000000"/>
        <request index="5"  response="000000110000000000" foes="000000110000000000"/>
        <request index="6"  response="000001110000001111" foes="110001110000001111"/>
        <request index="7"  response="001001110000001110" foes="001011110000001110"/>
        <request index="8"  response="001000001000001000" foes="001000001000001000"/>
        <request index="9"  response="000000000000000000" foes="001000000100001000"/>
        <request index="10" response="000000000000000000" foes="011000000011111000"/>
        <request index="11" response="000000000000000000" foes="011000000011111000"/>
        <request index="12" response="000000000000000111" foes="111000000011000111"/>
        <request index="13" response="000000000010000110" foes="000000000010000110"/>
        <request index="14" response="000000000000000110" foes="000000000000000110"/>
        <request index="15" response="000001111000001110" foes="000001111110001110"/>
        <request index="16" response="000001110001001110" foes="000001110001011110"/>
        <request index="17" response="000001000001000001" foes="000001000001000001"/>
    </junction>
    <junction id="cluster_1789928382_664166124_664166125_664166127" type="priority" x="1074.98" y="869.83" incLanes="142575655#10_0 142575655#10_1 142575692#6_0 142575692#6_1 143308521#8_0 143308521#8_1 142575685#1_0 142575685#1_1" intLanes="" shape="1080.95,880.99 1087.38,872.81 1086.04,867.93 1070.62,858.76 1066.58,859.04 1062.12,868.44 1062.80,870.95 1077.73,881.99">
        <request index="0"  response="0000000000100000" foes="1000010000100000"/>
        <request index="1"  response="0111000001100000" foes="0111110001100000"/>
        <request index="2"  response="0110001101100000" foes="0110001111100000"/>
        <request index="3"  response="0100001000010000" foes="0100001000010000"/>
        <request index="4"  response="0000000000000000" foes="0100001000001000"/>
        <request index="5"  response="0000000000000000" foes="1100011000000111"/>
        <request index="6"  response="0011000000000000" foes="0011111000000110"/>
        <request index="7"  response="0010000100000100" foes="0010000100000100"/>
        <request index="8"  response="0010000000000000" foes="0010000010000100"/>
        <request index="9"  response="0110000001110000" foes="0110000001111100"/>
        <request index="10" response="0110000001100011" foes="1110000001100011"/>
        <request index="11" response="0001000001000010" foes="0001000001000010"/>
        <request index="12" response="0000000000000000" foes="0000100001000010"/>
        <request index="13" response="0000000000000000" foes="0000011111000110"/>
        <request index="14" response="0000000000110000" foes="0000011000111110"/>
        <request index="15" response="0000010000100001" foes="0000010000100001"/>
    </junction>
    <junction id="cluster_2293276823_2293276824_2293276825_2293276826_2293276827_2697454316_30618470_36268429_493585805_493585807_493585811_493585812" type="traffic_light" x="1701.79" y="956.27" incLanes="143308552#1_0 143308552#1_1 143308552#1_2" intLanes="" shape="1696.79,961.28 1690.15,967.93 1713.57,945.09 1706.75,951.56">
        <request index="0" response="0" foes="0"/>
    </junction>
    <junction id="cluster_2648427259_2648427260_3180391891_3180391894_38919786" type="priority" x="1301.31" y="1077.83" incLanes="142575655#1_0 142575655#1_1 142575687#1_0 142575687#1_1 -142575655#4_0 -142575655#4_1" intLanes="" shape="1305.44,1083.80 1312.48,1076.14 1312.54,1072.99 1304.64,1066.23 1301.87,1066.39 1294.84,1074.05">
        <request index="0" response="000000000" foes="100010000"/>
        <request index="1" response="011000000" foes="011110000"/>
        <request index="2" response="010001000" foes="010001000"/>
        <request index="3" response="010000000" foes="010000100"/>
        <request index="4" response="010000011" foes="110000011"/>
        <request index="5" response="001000010" foes="001000010"/>
        <request index="6" response="000000000" foes="000100010"/>
        <request index="7" response="000000000" foes="000011110"/>
        <request index="8" response="000010001" foes="000010001"/>
    </junction>
    <junction id="cluster_2697454314_2697454315_3246050920_3246050921_38918157_493585795_567607201_57343487_945141958_945142201" type="traffic_light" x="1626.56" y="881.77" incLanes="670062908#1_0 670062908#1_1 670062908#1_2 143308542#16_0 143308542#16_1 143308542#16_2 -31050360#2_0 -31050360#2_1 -31050360#2_2" intLanes="" shape="1623.17,901.19 1646.28,877.88 1630.78,862.58 1606.95,885.28 1607.88,888.46 1619.13,899.27">
        <request index="0"  response="00000000000" foes="10001000000"/>
        <request index="1"  response="00000000000" foes="01111000000"/>
        <request index="2"  response="00000000000" foes="01111000000"/>
        <request index="3"  response="01000110000" foes="01000110000"/>
        <request index="4"  response="00000000000" foes="01000001000"/>
        <request index="5"  response="00000000000" foes="01000001000"/>
        <request index="6"  response="00000000111" foes="11000000111"/>
        <request index="7"  response="00000000110" foes="00000000110"/>
        <request index="8"  response="00000000110" foes="00000000110"/>
        <request index="9"  response="00001110110" foes="00001111110"/>
        <request index="10" response="00001000001" foes="00001000001"/>
    </junction>
    <junction id="cluster_3351106797_5383669310" type="priority" x="1281.06" y="680.53" incLanes="71028777#0_0 71028777#0_1 -71028777#2_0 -71028777#2_1" intLanes="" shape="1283.50,685.68 1283.26,675.28 1278.62,675.39 1278.86,685.79">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="cluster_38919770_5950267701_736234760" type="priority" x="1088.09" y="1116.14" incLanes="52081075#11_0 52081075#11_1 412992935#2_0" intLanes="" shape="1098.75,1112.00 1091.12,1104.94 1088.30,1105.03 1078.43,1116.04">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="cluster_5383645778_702256928" type="priority" x="1525.84" y="945.85" incLanes="142575701#0_0 -142575701#2_0" intLanes="" shape="1524.12,948.62 1528.50,943.96 1527.55,943.07 1523.19,947.75">
        <request index="0" response="0000" foes="1000"/>
        <request index="1" response="0100" foes="0100"/>
        <request index="2" response="0000" foes="0010"/>
        <request index="3" response="0001" foes="0001"/>
    </junction>
    <junction id="cluster_56231598_56242441_945141732_945141877" type="priority" x="1159.45" y="543.31" incLanes="143308546#15_0 143308546#15_1 143308546#15_2 143308542#0_0 143308542#0_1 143308542#0_2" intLanes="" shape="1160.87,555.33 1168.86,534.92 1156.81,530.55 1150.61,552.20">
        <request index="0" response="000000" foes="100000"/>
        <request index="1" response="000000" foes="100000"/>
        <request index="2" response="011000" foes="011000"/>
        <request index="3" response="000000" foes="000100"/>
        <request index="4" response="000000" foes="000100"/>
        <request index="5" response="000011" foes="000011"/>
    </junction>

    <connection from="-142575655#1" to="142575655#1" fromLane="1" toLane="1" dir="t" state="M"/>
    <connection from="-142575655#10" to="-142575655#9" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575655#10" to="142575655#10" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575655#4" to="-142575687#1" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="-142575655#4" to="-142575655#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575655#4" to="142575655#4" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575655#5" to="-142575655#4" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575655#5" to="142575655#5" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575655#6" to="-142575655#5" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575655#6" to="142575655#6" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575655#7" to="-52081075#7" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="-142575655#7" to="-142575655#6" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575655#7" to="52081075#8" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="-142575655#7" to="142575655#7" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575655#8" to="-142575655#7" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575655#8" to="142575655#8" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575655#9" to="-142575655#8" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575655#9" to="142575655#9" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575656#10" to="-142575656#9" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575656#10" to="142575656#10" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575656#11" to="-142575656#10" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575656#11" to="142575674#0" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="-142575656#11" to="142575656#11" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575656#12" to="-142575656#11" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575656#12" to="142575656#12" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575656#14" to="143308505#0" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="-142575656#14" to="-142575656#12" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575656#14" to="142575656#14" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575656#15" to="-142575656#14" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575656#15" to="142575656#15" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575656#5" to="142575656#5" fromLane="1" toLane="1" dir="t" state="M"/>
    <connection from="-142575656#6" to="-142575656#5" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575656#6" to="142575656#6" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575656#7" to="142575704#2" fromLane="1" toLane="1" dir="r" state="m"/>
    <connection from="-142575656#7" to="-142575656#6" fromLane="1" toLane="1" dir="s" state="m"/>
    <connection from="-142575656#7" to="-142575704#1" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="-142575656#7" to="142575656#7" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575656#8" to="-142575656#7" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575656#8" to="142575656#8" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575656#9" to="-142575656#8" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575656#9" to="142575656#9" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575659#0" to="-71028774#1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="-142575659#0" to="142575659#0" fromLane="0" toLane="1" dir="t" state="m"/>
    <connection from="-142575659#1" to="-142575659#0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="-142575659#1" to="142575659#1" fromLane="0" toLane="1" dir="t" state="m"/>
    <connection from="-142575674#0" to="142575656#11" fromLane="1" toLane="1" dir="r" state="m"/>
    <connection from="-142575674#0" to="-142575656#10" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="-142575674#0" to="142575674#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575674#1" to="-142575674#0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575674#1" to="142575674#1" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575674#2" to="-142575674#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575674#2" to="142575674#2" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575674#5" to="142575688#0" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="-142575674#5" to="-142575674#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575674#5" to="142575674#3" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575677#2" to="142575677#2" fromLane="1" toLane="1" dir="t" state="M"/>
    <connection from="-142575677#3" to="-142575677#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575677#3" to="142575677#3" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575687#0" to="-142575710#0" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="-142575687#0" to="143308493#0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575687#0" to="142575710#2" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="-142575687#0" to="142575687#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575687#1" to="-142575687#0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575687#1" to="142575687#1" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575688#0" to="-142575674#2" fromLane="1" toLane="1" dir="r" state="m"/>
    <connection from="-142575688#0" to="142575674#3" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="-142575688#0" to="142575688#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575688#1" to="-142575688#0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575688#1" to="142575688#1" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575688#2" to="-142575688#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575688#2" to="142575688#2" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575688#3" to="-142575688#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575688#3" to="142575688#3" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575688#4" to="142575691#2" fromLane="1" toLane="1" dir="r" state="m"/>
    <connection from="-142575688#4" to="-142575688#3" fromLane="1" toLane="1" dir="s" state="m"/>
    <connection from="-142575688#4" to="-142575691#1" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="-142575688#4" to="142575688#4" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575688#5" to="-142575688#4" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575688#5" to="142575688#5" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575688#6" to="-142575688#5" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575688#6" to="142575688#6" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575688#7" to="-142575688#6" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575688#7" to="142575688#7" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575689" to="-52081075#3" fromLane="0" toLane="1" dir="r" state="m"/>
    <connection from="-142575689" to="52081075#4" fromLane="0" toLane="1" dir="l" state="m"/>
    <connection from="-142575689" to="142575689" fromLane="0" toLane="1" dir="t" state="m"/>
    <connection from="-142575690#5" to="142575690#5" fromLane="0" toLane="1" dir="t" state="M"/>
    <connection from="-142575690#6" to="-142575690#5" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="-142575690#6" to="142575690#6" fromLane="0" toLane="1" dir="t" state="m"/>
    <connection from="-142575690#7" to="-142575690#6" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="-142575690#7" to="142575690#7" fromLane="0" toLane="1" dir="t" state="m"/>
    <connection from="-142575690#8" to="-142575690#7" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="-142575690#8" to="142575690#8" fromLane="0" toLane="1" dir="t" state="m"/>
    <connection from="-142575691#0" to="143308542#8" fromLane="1" toLane="1" dir="r" state="m"/>
    <connection from="-142575691#0" to="142575691#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575691#1" to="-142575691#0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575691#1" to="142575691#1" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575691#2" to="-142575688#3" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="-142575691#2" to="-142575691#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575691#2" to="142575688#4" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="-142575691#2" to="142575691#2" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575701#0" to="-318210378#0" fromLane="0" toLane="1" dir="r" state="m"/>
    <connection from="-142575701#0" to="143308527#0" fromLane="0" toLane="1" dir="s" state="m"/>
    <connection from="-142575701#0" to="318210378#2" fromLane="0" toLane="1" dir="l" state="m"/>
    <connection from="-142575701#0" to="142575701#0" fromLane="0" toLane="0" dir="t" state="m"/>
    <connection from="-142575701#2" to="-142575701#0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="-142575701#2" to="142575701#2" fromLane="0" toLane="0" dir="t" state="m"/>
    <connection from="-142575701#3" to="-142575701#2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="-142575701#3" to="142575701#3" fromLane="0" toLane="0" dir="t" state="="/>
    <connection from="-142575704#0" to="143308542#14" fromLane="1" toLane="1" dir="r" state="m"/>
    <connection from="-142575704#0" to="142575704#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575704#1" to="-142575704#0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575704#1" to="142575704#1" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575704#2" to="-142575656#6" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="-142575704#2" to="-142575704#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575704#2" to="142575656#7" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="-142575704#2" to="142575704#2" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575710#0" to="52081075#6" fromLane="1" toLane="1" dir="r" state="m"/>
    <connection from="-142575710#0" to="-52081075#4" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="-142575710#0" to="142575710#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575710#2" to="142575687#0" fromLane="1" toLane="1" dir="r" state="m"/>
    <connection from="-142575710#2" to="-142575710#0" fromLane="1" toLane="1" dir="s" state="m"/>
    <connection from="-142575710#2" to="143308493#0" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="-142575710#2" to="142575710#2" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575710#3" to="-142575710#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575710#3" to="142575710#3" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575710#4" to="-142575710#3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575710#4" to="142575710#4" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-142575710#5" to="-142575710#4" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-142575710#5" to="142575710#5" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-143308493#0" to="142575710#2" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="-143308493#0" to="142575687#0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-143308493#0" to="-142575710#0" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="-143308493#0" to="143308493#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-143308493#1" to="-143308493#0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-143308493#1" to="143308493#1" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-143308493#2" to="-142575701#3" fromLane="1" toLane="0" dir="r" state="M"/>
    <connection from="-143308493#2" to="-143308493#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-143308493#2" to="143308493#2" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-143308493#3" to="-143308493#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-143308493#3" to="143308493#3" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-143308505#0" to="-142575656#12" fromLane="1" toLane="1" dir="r" state="m"/>
    <connection from="-143308505#0" to="142575656#14" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="-143308505#0" to="143308505#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-143308505#1" to="-143308505#0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-143308505#1" to="143308505#1" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-143308505#2" to="-143308505#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-143308505#2" to="143308505#2" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-143308521#6" to="143308521#6" fromLane="1" toLane="1" dir="t" state="M"/>
    <connection from="-143308521#7" to="-143308521#6" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-143308521#7" to="143308521#7" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-143308521#8" to="-143308521#7" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-143308521#8" to="143308521#8" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-143308527#0" to="318210378#2" fromLane="1" toLane="1" dir="r" state="m"/>
    <connection from="-143308527#0" to="142575701#0" fromLane="1" toLane="0" dir="s" state="m"/>
    <connection from="-143308527#0" to="-318210378#0" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="-143308527#0" to="143308527#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-143308527#1" to="-143308527#0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-143308527#1" to="143308527#1" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-143308527#2" to="-143308527#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-143308527#2" to="143308527#2" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-143308527#3" to="-143308527#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-143308527#3" to="143308527#3" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-143308527#5" to="-143308527#3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-143308527#5" to="143308527#5" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-143308527#6" to="-143308527#5" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-143308527#6" to="143308527#6" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-147859765#0" to="-142575656#15" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="-147859765#0" to="-142575691#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-147859765#0" to="147859766" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-24733698#0" to="-142575689" fromLane="1" toLane="0" dir="r" state="M"/>
    <connection from="-24733698#0" to="24733698#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-24733698#1" to="-24733698#0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-24733698#1" to="71028777#0" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="-24733698#1" to="24733698#1" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-31050360#2" to="670062907#1" fromLane="1" toLane="1" tl="joinedS_1" linkIndex="4" dir="r" state="o"/>
    <connection from="-31050360#2" to="143308552#1" fromLane="2" toLane="2" tl="joinedS_1" linkIndex="5" dir="l" state="o"/>
    <connection from="-31050360#2" to="31050360#0" fromLane="2" toLane="1" tl="joinedS_1" linkIndex="6" dir="t" state="o"/>
    <connection from="-318210377#0" to="-31050360#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-318210377#0" to="-31050360#2" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from="-318210378#0" to="-318210377#0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-318210378#0" to="318210377#1" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-318210378#2" to="142575701#0" fromLane="1" toLane="0" dir="r" state="M"/>
    <connection from="-318210378#2" to="-318210378#0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-318210378#2" to="143308527#0" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="-318210378#2" to="318210378#2" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-318210378#3" to="-318210378#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-318210378#3" to="318210378#3" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-318210378#4" to="-142575710#5" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="-318210378#4" to="-318210378#3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-318210378#4" to="-142575677#3" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="-318210378#4" to="318210378#4" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-448097237" to="-143308527#6" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-448097237" to="143308527#7" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-52081075#10" to="-52081075#9" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-52081075#10" to="52081075#10" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-52081075#11" to="-52081075#10" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-52081075#11" to="52081075#11" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-52081075#2" to="143308546#3" fromLane="1" toLane="1" tl="GS_cluster_1704693650_1866350919_38920778_671564358" linkIndex="14" dir="r" state="o"/>
    <connection from="-52081075#2" to="-142575674#5" fromLane="1" toLane="1" tl="GS_cluster_1704693650_1866350919_38920778_671564358" linkIndex="15" dir="s" state="o"/>
    <connection from="-52081075#2" to="143308542#11" fromLane="1" toLane="2" tl="GS_cluster_1704693650_1866350919_38920778_671564358" linkIndex="16" dir="l" state="o"/>
    <connection from="-52081075#2" to="52081075#0" fromLane="1" toLane="1" tl="GS_cluster_1704693650_1866350919_38920778_671564358" linkIndex="17" dir="t" state="o"/>
    <connection from="-52081075#3" to="-52081075#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-52081075#3" to="52081075#3" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-52081075#4" to="142575689" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="-52081075#4" to="-52081075#3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-52081075#4" to="52081075#4" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-52081075#6" to="-52081075#4" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-52081075#6" to="142575710#0" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="-52081075#6" to="52081075#6" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-52081075#7" to="-52081075#6" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-52081075#7" to="52081075#7" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-52081075#8" to="142575655#7" fromLane="1" toLane="1" dir="r" state="m"/>
    <connection from="-52081075#8" to="-52081075#7" fromLane="1" toLane="1" dir="s" state="m"/>
    <connection from="-52081075#8" to="-142575655#6" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="-52081075#8" to="52081075#8" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-52081075#9" to="-52081075#8" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-52081075#9" to="52081075#9" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-71028774#0" to="142575693#3" fromLane="0" toLane="1" tl="cluster_1560224191_1560224195_2697454310_443598395" linkIndex="8" dir="r" state="o"/>
    <connection from="-71028774#0" to="-71028777#2" fromLane="0" toLane="1" tl="cluster_1560224191_1560224195_2697454310_443598395" linkIndex="9" dir="s" state="o"/>
    <connection from="-71028774#0" to="142575692#3" fromLane="0" toLane="1" tl="cluster_1560224191_1560224195_2697454310_443598395" linkIndex="10" dir="l" state="o"/>
    <connection from="-71028774#0" to="71028774#0" fromLane="0" toLane="1" tl="cluster_1560224191_1560224195_2697454310_443598395" linkIndex="11" dir="t" state="o"/>
    <connection from="-71028774#1" to="-71028774#0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="-71028774#1" to="71028774#1" fromLane="0" toLane="1" dir="t" state="m"/>
    <connection from="-71028777#0" to="24733698#1" fromLane="1" toLane="1" dir="r" state="m"/>
    <connection from="-71028777#0" to="-24733698#0" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="-71028777#0" to="71028777#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="-71028777#2" to="-71028777#0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="-71028777#2" to="71028777#2" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575655#1" to="142575655#4" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575655#1" to="-142575687#1" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="142575655#1" to="-142575655#1" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575655#10" to="142575686#0" fromLane="1" toLane="1" dir="r" state="m"/>
    <connection from="142575655#10" to="-143308521#8" fromLane="1" toLane="1" dir="s" state="m"/>
    <connection from="142575655#10" to="142575693#0" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="142575655#10" to="-142575655#10" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575655#4" to="142575655#5" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575655#4" to="-142575655#4" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575655#5" to="142575655#6" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575655#5" to="-142575655#5" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575655#6" to="52081075#8" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="142575655#6" to="142575655#7" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575655#6" to="-52081075#7" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="142575655#6" to="-142575655#6" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575655#7" to="142575655#8" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575655#7" to="-142575655#7" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575655#8" to="142575655#9" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575655#8" to="-142575655#8" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575655#9" to="142575655#10" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575655#9" to="-142575655#9" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575656#10" to="142575674#0" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="142575656#10" to="142575656#11" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575656#10" to="-142575656#10" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575656#11" to="142575656#12" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575656#11" to="-142575656#11" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575656#12" to="142575656#14" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575656#12" to="143308505#0" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="142575656#12" to="-142575656#12" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575656#14" to="142575656#15" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575656#14" to="-142575656#14" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575656#15" to="-142575691#2" fromLane="1" toLane="1" dir="r" state="m"/>
    <connection from="142575656#15" to="147859766" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="142575656#15" to="-142575656#15" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575656#5" to="142575656#6" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575656#5" to="-142575656#5" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575656#6" to="-142575704#1" fromLane="1" toLane="1" dir="r" state="m"/>
    <connection from="142575656#6" to="142575656#7" fromLane="1" toLane="1" dir="s" state="m"/>
    <connection from="142575656#6" to="142575704#2" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="142575656#6" to="-142575656#6" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575656#7" to="142575656#8" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575656#7" to="-142575656#7" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575656#8" to="142575656#9" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575656#8" to="-142575656#8" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575656#9" to="142575656#10" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575656#9" to="-142575656#9" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575659#0" to="142575659#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575659#0" to="-142575659#0" fromLane="1" toLane="0" dir="t" state="m"/>
    <connection from="142575659#1" to="-142575659#1" fromLane="1" toLane="0" dir="t" state="M"/>
    <connection from="142575674#0" to="142575674#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575674#0" to="-142575674#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575674#1" to="142575674#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575674#1" to="-142575674#1" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575674#2" to="142575674#3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575674#2" to="142575688#0" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="142575674#2" to="-142575674#2" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575674#3" to="143308542#11" fromLane="1" toLane="1" tl="GS_cluster_1704693650_1866350919_38920778_671564358" linkIndex="5" dir="r" state="o"/>
    <connection from="142575674#3" to="52081075#0" fromLane="1" toLane="1" tl="GS_cluster_1704693650_1866350919_38920778_671564358" linkIndex="6" dir="s" state="o"/>
    <connection from="142575674#3" to="143308546#3" fromLane="1" toLane="2" tl="GS_cluster_1704693650_1866350919_38920778_671564358" linkIndex="7" dir="l" state="o"/>
    <connection from="142575674#3" to="-142575674#5" fromLane="1" toLane="1" tl="GS_cluster_1704693650_1866350919_38920778_671564358" linkIndex="8" dir="t" state="o"/>
    <connection from="142575677#2" to="142575677#3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575677#2" to="-142575677#2" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575677#3" to="318210378#4" fromLane="1" toLane="1" dir="r" state="m"/>
    <connection from="142575677#3" to="-142575710#5" fromLane="1" toLane="1" dir="s" state="m"/>
    <connection from="142575677#3" to="-318210378#3" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="142575677#3" to="-142575677#3" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575685#0" to="142575685#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575685#1" to="-143308521#8" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="142575685#1" to="142575693#0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575685#1" to="-142575655#10" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="142575685#1" to="142575686#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575686#0" to="142575686#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575686#1" to="142575686#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575686#2" to="142575686#3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575686#3" to="142575686#4" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575686#4" to="142575685#0" fromLane="1" toLane="1" dir="l" state="M"/>
    <connection from="142575687#0" to="142575687#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575687#0" to="-142575687#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575687#1" to="-142575655#1" fromLane="1" toLane="1" dir="r" state="m"/>
    <connection from="142575687#1" to="142575655#4" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="142575687#1" to="-142575687#1" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575688#0" to="142575688#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575688#0" to="-142575688#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575688#1" to="142575688#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575688#1" to="-142575688#1" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575688#2" to="142575688#3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575688#2" to="-142575688#2" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575688#3" to="-142575691#1" fromLane="1" toLane="1" dir="r" state="m"/>
    <connection from="142575688#3" to="142575688#4" fromLane="1" toLane="1" dir="s" state="m"/>
    <connection from="142575688#3" to="142575691#2" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="142575688#3" to="-142575688#3" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575688#4" to="142575688#5" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575688#4" to="-142575688#4" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575688#5" to="142575688#6" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575688#5" to="-142575688#5" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575688#6" to="142575688#7" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575688#6" to="-142575688#6" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575688#7" to="-142575688#7" fromLane="1" toLane="1" dir="t" state="M"/>
    <connection from="142575689" to="24733698#0" fromLane="1" toLane="1" dir="l" state="M"/>
    <connection from="142575689" to="-142575689" fromLane="1" toLane="0" dir="t" state="m"/>
    <connection from="142575690#5" to="142575690#6" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575690#5" to="-142575690#5" fromLane="1" toLane="0" dir="t" state="m"/>
    <connection from="142575690#6" to="142575690#7" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575690#6" to="-142575690#6" fromLane="1" toLane="0" dir="t" state="m"/>
    <connection from="142575690#7" to="142575690#8" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575690#7" to="-142575690#7" fromLane="1" toLane="0" dir="t" state="m"/>
    <connection from="142575690#8" to="142575693#5" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="142575690#8" to="-142575690#8" fromLane="1" toLane="0" dir="t" state="m"/>
    <connection from="142575691#0" to="142575691#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575691#0" to="-142575691#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575691#1" to="142575688#4" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="142575691#1" to="142575691#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575691#1" to="-142575688#3" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="142575691#1" to="-142575691#1" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575691#2" to="147859766" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575691#2" to="-142575656#15" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="142575691#2" to="-142575691#2" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575692#0" to="142575692#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575692#2" to="-71028777#2" fromLane="1" toLane="1" tl="cluster_1560224191_1560224195_2697454310_443598395" linkIndex="4" dir="r" state="O"/>
    <connection from="142575692#2" to="142575692#3" fromLane="1" toLane="1" tl="cluster_1560224191_1560224195_2697454310_443598395" linkIndex="5" dir="s" state="O"/>
    <connection from="142575692#2" to="71028774#0" fromLane="1" toLane="1" tl="cluster_1560224191_1560224195_2697454310_443598395" linkIndex="6" dir="l" state="o"/>
    <connection from="142575692#2" to="142575693#3" fromLane="1" toLane="1" tl="cluster_1560224191_1560224195_2697454310_443598395" linkIndex="7" dir="t" state="o"/>
    <connection from="142575692#3" to="142575692#5" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575692#5" to="142575692#6" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575692#6" to="-142575655#10" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="142575692#6" to="142575686#0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575692#6" to="-143308521#8" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="142575692#6" to="142575693#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575693#0" to="142575693#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575693#1" to="142575693#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575693#2" to="71028774#0" fromLane="1" toLane="1" tl="cluster_1560224191_1560224195_2697454310_443598395" linkIndex="12" dir="r" state="O"/>
    <connection from="142575693#2" to="142575693#3" fromLane="1" toLane="1" tl="cluster_1560224191_1560224195_2697454310_443598395" linkIndex="13" dir="s" state="O"/>
    <connection from="142575693#2" to="-71028777#2" fromLane="1" toLane="1" tl="cluster_1560224191_1560224195_2697454310_443598395" linkIndex="14" dir="l" state="o"/>
    <connection from="142575693#2" to="142575692#3" fromLane="1" toLane="1" tl="cluster_1560224191_1560224195_2697454310_443598395" linkIndex="15" dir="t" state="o"/>
    <connection from="142575693#3" to="142575693#4" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575693#4" to="-142575690#8" fromLane="1" toLane="0" dir="r" state="M"/>
    <connection from="142575693#4" to="142575693#5" fromLane="1" toLane="1" dir="s" state="m"/>
    <connection from="142575693#5" to="143308546#13" fromLane="1" toLane="1" dir="r" state="m"/>
    <connection from="142575701#0" to="142575701#2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="142575701#0" to="-142575701#0" fromLane="0" toLane="0" dir="t" state="m"/>
    <connection from="142575701#2" to="142575701#3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="142575701#2" to="-142575701#2" fromLane="0" toLane="0" dir="t" state="="/>
    <connection from="142575701#3" to="-143308493#1" fromLane="0" toLane="1" dir="r" state="m"/>
    <connection from="142575701#3" to="143308493#2" fromLane="0" toLane="1" dir="l" state="m"/>
    <connection from="142575701#3" to="-142575701#3" fromLane="0" toLane="0" dir="t" state="m"/>
    <connection from="142575704#0" to="142575704#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575704#0" to="-142575704#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575704#1" to="142575656#7" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="142575704#1" to="142575704#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575704#1" to="-142575656#6" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="142575704#1" to="-142575704#1" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575704#2" to="-142575704#2" fromLane="1" toLane="1" dir="t" state="M"/>
    <connection from="142575710#0" to="143308493#0" fromLane="1" toLane="1" dir="r" state="m"/>
    <connection from="142575710#0" to="142575710#2" fromLane="1" toLane="1" dir="s" state="m"/>
    <connection from="142575710#0" to="142575687#0" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="142575710#0" to="-142575710#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575710#2" to="142575710#3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575710#2" to="-142575710#2" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575710#3" to="142575710#4" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575710#3" to="-142575710#3" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575710#4" to="142575710#5" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="142575710#4" to="-142575710#4" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="142575710#5" to="-318210378#3" fromLane="1" toLane="1" dir="r" state="m"/>
    <connection from="142575710#5" to="-142575677#3" fromLane="1" toLane="1" dir="s" state="m"/>
    <connection from="142575710#5" to="318210378#4" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="142575710#5" to="-142575710#5" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="143308493#0" to="143308493#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308493#0" to="-143308493#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="143308493#1" to="143308493#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308493#1" to="-142575701#3" fromLane="1" toLane="0" dir="l" state="m"/>
    <connection from="143308493#1" to="-143308493#1" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="143308493#2" to="143308493#3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308493#2" to="-143308493#2" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="143308493#3" to="670062907#5" fromLane="1" toLane="1" dir="r" state="m"/>
    <connection from="143308493#3" to="-143308493#3" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="143308505#0" to="143308505#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308505#0" to="-143308505#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="143308505#1" to="143308505#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308505#1" to="-143308505#1" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="143308505#2" to="-143308505#2" fromLane="1" toLane="1" dir="t" state="M"/>
    <connection from="143308521#6" to="143308521#7" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308521#6" to="-143308521#6" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="143308521#7" to="143308521#8" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308521#7" to="-143308521#7" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="143308521#8" to="142575693#0" fromLane="1" toLane="1" dir="r" state="m"/>
    <connection from="143308521#8" to="-142575655#10" fromLane="1" toLane="1" dir="s" state="m"/>
    <connection from="143308521#8" to="142575686#0" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="143308521#8" to="-143308521#8" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="143308527#0" to="143308527#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308527#0" to="-143308527#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="143308527#1" to="143308527#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308527#1" to="-143308527#1" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="143308527#2" to="143308527#3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308527#2" to="-143308527#2" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="143308527#3" to="143308527#5" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308527#3" to="-143308527#3" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="143308527#5" to="143308527#6" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308527#5" to="-143308527#5" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="143308527#6" to="143308527#7" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308527#6" to="-143308527#6" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="143308527#7" to="-448097237" fromLane="1" toLane="1" dir="t" state="M"/>
    <connection from="143308542#0" to="143308542#3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308542#0" to="143308542#3" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="143308542#0" to="670062902#2" fromLane="2" toLane="2" dir="t" state="m"/>
    <connection from="143308542#11" to="143308542#13" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308542#11" to="143308542#13" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="143308542#13" to="142575704#0" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="143308542#13" to="143308542#14" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308542#13" to="143308542#14" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="143308542#14" to="143308542#15" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308542#14" to="143308542#15" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="143308542#15" to="143308542#16" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308542#15" to="143308542#16" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="143308542#16" to="143308552#1" fromLane="1" toLane="1" tl="joinedS_1" linkIndex="0" dir="s" state="O"/>
    <connection from="143308542#16" to="143308552#1" fromLane="2" toLane="2" tl="joinedS_1" linkIndex="1" dir="s" state="O"/>
    <connection from="143308542#16" to="31050360#0" fromLane="2" toLane="1" tl="joinedS_1" linkIndex="2" dir="l" state="o"/>
    <connection from="143308542#16" to="670062907#1" fromLane="2" toLane="2" tl="joinedS_1" linkIndex="3" dir="t" state="o"/>
    <connection from="143308542#3" to="143308542#4" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308542#3" to="143308542#4" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="143308542#4" to="143308542#6" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308542#4" to="143308542#6" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="143308542#6" to="143308542#7" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308542#6" to="143308542#7" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="143308542#7" to="142575691#0" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="143308542#7" to="143308542#8" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308542#7" to="143308542#8" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="143308542#8" to="-142575674#5" fromLane="1" toLane="1" tl="GS_cluster_1704693650_1866350919_38920778_671564358" linkIndex="9" dir="r" state="O"/>
    <connection from="143308542#8" to="143308542#11" fromLane="1" toLane="1" tl="GS_cluster_1704693650_1866350919_38920778_671564358" linkIndex="10" dir="s" state="O"/>
    <connection from="143308542#8" to="143308542#11" fromLane="2" toLane="2" tl="GS_cluster_1704693650_1866350919_38920778_671564358" linkIndex="11" dir="s" state="O"/>
    <connection from="143308542#8" to="52081075#0" fromLane="2" toLane="1" tl="GS_cluster_1704693650_1866350919_38920778_671564358" linkIndex="12" dir="l" state="o"/>
    <connection from="143308542#8" to="143308546#3" fromLane="2" toLane="2" tl="GS_cluster_1704693650_1866350919_38920778_671564358" linkIndex="13" dir="t" state="o"/>
    <connection from="143308546#10" to="143308546#11" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308546#10" to="143308546#11" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="143308546#11" to="143308546#12" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308546#11" to="143308546#12" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="143308546#12" to="143308546#13" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308546#12" to="143308546#13" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="143308546#13" to="143308546#14" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308546#13" to="143308546#14" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="143308546#14" to="143308546#15" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308546#14" to="143308546#15" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="143308546#15" to="670062902#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308546#15" to="670062902#2" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="143308546#15" to="143308542#3" fromLane="2" toLane="2" dir="t" state="m"/>
    <connection from="143308546#3" to="143308546#5" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308546#3" to="143308546#5" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="143308546#5" to="-24733698#1" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="143308546#5" to="143308546#6" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308546#5" to="143308546#6" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="143308546#6" to="143308546#7" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308546#6" to="143308546#7" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="143308546#7" to="143308546#9" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308546#7" to="143308546#9" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="143308546#9" to="142575692#0" fromLane="1" toLane="1" dir="R" state="M"/>
    <connection from="143308546#9" to="143308546#10" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="143308546#9" to="143308546#10" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="143308552#1" to="670062909#1" fromLane="2" toLane="2" tl="joinedS_0" linkIndex="9" dir="t" state="O"/>
    <connection from="143308587#0" to="143308590#0" fromLane="2" toLane="2" dir="t" state="M"/>
    <connection from="143308590#0" to="143308542#0" fromLane="1" toLane="1" tl="GS_cluster_1560223815_1560223847_301292612_56231397" linkIndex="4" dir="r" state="O"/>
    <connection from="143308590#0" to="143308542#0" fromLane="2" toLane="2" tl="GS_cluster_1560223815_1560223847_301292612_56231397" linkIndex="5" dir="r" state="O"/>
    <connection from="143308590#0" to="143308587#0" fromLane="2" toLane="2" tl="GS_cluster_1560223815_1560223847_301292612_56231397" linkIndex="7" dir="t" state="o"/>
    <connection from="147859766" to="-147859765#0" fromLane="1" toLane="1" dir="t" state="M"/>
    <connection from="24733698#0" to="71028777#0" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="24733698#0" to="24733698#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="24733698#0" to="-24733698#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="24733698#1" to="143308546#6" fromLane="1" toLane="1" dir="r" state="m"/>
    <connection from="24733698#1" to="-24733698#1" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="257072322#1" to="257072322#2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="257072322#2" to="412992935#0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="259433184#0" to="257072322#1" fromLane="0" toLane="0" dir="t" state="M"/>
    <connection from="31050360#0" to="318210377#0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="318210377#0" to="318210377#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="318210377#0" to="-318210377#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="318210377#1" to="143308527#0" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="318210377#1" to="318210378#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="318210377#1" to="142575701#0" fromLane="1" toLane="0" dir="l" state="m"/>
    <connection from="318210377#1" to="-318210378#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="318210378#2" to="318210378#3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="318210378#2" to="-318210378#2" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="318210378#3" to="-142575677#3" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="318210378#3" to="318210378#4" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="318210378#3" to="-142575710#5" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="318210378#3" to="-318210378#3" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="318210378#4" to="-318210378#4" fromLane="1" toLane="1" dir="t" state="M"/>
    <connection from="412992929#0" to="412992929#1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="412992929#1" to="412992929#2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="412992929#2" to="259433184#0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="412992935#0" to="412992935#1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="412992935#1" to="412992935#2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="412992935#2" to="-52081075#11" fromLane="0" toLane="1" dir="r" state="M"/>
    <connection from="412992935#2" to="412992929#0" fromLane="0" toLane="0" dir="t" state="m"/>
    <connection from="52081075#0" to="52081075#3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="52081075#0" to="-52081075#2" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="52081075#10" to="52081075#11" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="52081075#10" to="-52081075#10" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="52081075#11" to="412992929#0" fromLane="1" toLane="0" dir="l" state="M"/>
    <connection from="52081075#11" to="-52081075#11" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="52081075#3" to="52081075#4" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="52081075#3" to="142575689" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="52081075#3" to="-52081075#3" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="52081075#4" to="142575710#0" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="52081075#4" to="52081075#6" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="52081075#4" to="-52081075#4" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="52081075#6" to="52081075#7" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="52081075#6" to="-52081075#6" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="52081075#7" to="-142575655#6" fromLane="1" toLane="1" dir="r" state="m"/>
    <connection from="52081075#7" to="52081075#8" fromLane="1" toLane="1" dir="s" state="m"/>
    <connection from="52081075#7" to="142575655#7" fromLane="1" toLane="1" dir="l" state="m"/>
    <connection from="52081075#7" to="-52081075#7" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="52081075#8" to="52081075#9" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="52081075#8" to="-52081075#8" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="52081075#9" to="52081075#10" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="52081075#9" to="-52081075#9" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="670062902#2" to="670062902#3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="670062902#2" to="670062902#3" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="670062902#3" to="143308587#0" fromLane="2" toLane="2" tl="GS_cluster_1560223815_1560223847_301292612_56231397" linkIndex="2" dir="l" state="O"/>
    <connection from="670062902#3" to="143308542#0" fromLane="2" toLane="2" tl="GS_cluster_1560223815_1560223847_301292612_56231397" linkIndex="3" dir="t" state="o"/>
    <connection from="670062907#1" to="670062907#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="670062907#1" to="670062907#2" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="670062907#2" to="670062907#3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="670062907#2" to="670062907#3" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="670062907#3" to="670062907#4" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="670062907#3" to="670062907#4" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="670062907#4" to="-143308493#3" fromLane="1" toLane="1" dir="r" state="M"/>
    <connection from="670062907#4" to="670062907#5" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="670062907#4" to="670062907#5" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="670062907#5" to="670062907#6" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="670062907#5" to="670062907#6" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from="670062907#6" to="52081075#0" fromLane="1" toLane="1" tl="GS_cluster_1704693650_1866350919_38920778_671564358" linkIndex="0" dir="r" state="O"/>
    <connection from="670062907#6" to="143308546#3" fromLane="1" toLane="1" tl="GS_cluster_1704693650_1866350919_38920778_671564358" linkIndex="1" dir="s" state="O"/>
    <connection from="670062907#6" to="143308546#3" fromLane="2" toLane="2" tl="GS_cluster_1704693650_1866350919_38920778_671564358" linkIndex="2" dir="s" state="O"/>
    <connection from="670062907#6" to="-142575674#5" fromLane="2" toLane="1" tl="GS_cluster_1704693650_1866350919_38920778_671564358" linkIndex="3" dir="l" state="o"/>
    <connection from="670062907#6" to="143308542#11" fromLane="2" toLane="2" tl="GS_cluster_1704693650_1866350919_38920778_671564358" linkIndex="4" dir="t" state="o"/>
    <connection from="670062908#1" to="31050360#0" fromLane="1" toLane="1" tl="joinedS_1" linkIndex="7" dir="r" state="O"/>
    <connection from="670062908#1" to="670062907#1" fromLane="1" toLane="1" tl="joinedS_1" linkIndex="8" dir="s" state="O"/>
    <connection from="670062908#1" to="670062907#1" fromLane="2" toLane="2" tl="joinedS_1" linkIndex="9" dir="s" state="O"/>
    <connection from="670062908#1" to="143308552#1" fromLane="2" toLane="2" tl="joinedS_1" linkIndex="10" dir="t" state="o"/>
    <connection from="670062909#1" to="670062908#1" fromLane="1" toLane="1" tl="joinedS_0" linkIndex="0" dir="s" state="O"/>
    <connection from="670062909#1" to="670062908#1" fromLane="2" toLane="2" tl="joinedS_0" linkIndex="1" dir="s" state="O"/>
    <connection from="71028774#0" to="71028774#1" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="71028774#0" to="-71028774#0" fromLane="1" toLane="0" dir="t" state="m"/>
    <connection from="71028774#1" to="142575659#0" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="71028774#1" to="-71028774#1" fromLane="1" toLane="0" dir="t" state="m"/>
    <connection from="71028777#0" to="71028777#2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from="71028777#0" to="-71028777#0" fromLane="1" toLane="1" dir="t" state="m"/>
    <connection from="71028777#2" to="142575692#3" fromLane="1" toLane="1" tl="cluster_1560224191_1560224195_2697454310_443598395" linkIndex="0" dir="r" state="o"/>
    <connection from="71028777#2" to="71028774#0" fromLane="1" toLane="1" tl="cluster_1560224191_1560224195_2697454310_443598395" linkIndex="1" dir="s" state="o"/>
    <connection from="71028777#2" to="142575693#3" fromLane="1" toLane="1" tl="cluster_1560224191_1560224195_2697454310_443598395" linkIndex="2" dir="l" state="o"/>
    <connection from="71028777#2" to="-71028777#2" fromLane="1" toLane="1" tl="cluster_1560224191_1560224195_2697454310_443598395" linkIndex="3" dir="t" state="o"/>

</net>
