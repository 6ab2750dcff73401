<?xml version="1.0" ?>
<commonRoad timeStepSize="0.1" commonRoadVersion="2020a" author="C. Author" affiliation="TUM" source="CommonRoad Scenario Designer" benchmarkID="DEU_Fixture-4_1_T-1" date="2020-02-06" tags="legacy_tag">
  <location>
    <geoNameId>2867714</geoNameId>
    <gpsLatitude>48.1</gpsLatitude>
    <gpsLongitude>11.5</gpsLongitude>
    <geoTransformation><geoReference>+proj=utm +zone=32</geoReference></geoTransformation>
  </location>
  <scenarioTags>
    <urban/>
    <multi_lane/>
  </scenarioTags>
  <lanelet id="1">
    <leftBound>
      <point><x>0</x><y>3.5</y><z>512.0</z></point>
      <point><x>50</x><y>3.5</y><z>512.1</z></point>
      <lineMarking>dashed</lineMarking>
    </leftBound>
    <rightBound>
      <point><x>0</x><y>0</y></point>
      <point><x>50</x><y>0</y></point>
      <lineMarking>solid</lineMarking>
    </rightBound>
    <successor ref="3"/>
    <adjacentLeft ref="2" drivingDir="same"/>
    <stopLine><lineMarking>solid</lineMarking><trafficLightRef ref="60"/></stopLine>
    <laneletType>urban</laneletType>
    <laneletType>mainCarriageWay</laneletType>
    <userOneWay>vehicle</userOneWay>
    <trafficSignRef ref="50"/>
    <trafficLightRef ref="60"/>
  </lanelet>
  <lanelet id="2">
    <leftBound><point><x>0</x><y>7</y></point><point><x>50</x><y>7</y></point></leftBound>
    <rightBound><point><x>0</x><y>3.5</y></point><point><x>50</x><y>3.5</y></point></rightBound>
    <successor ref="4"/>
    <adjacentRight ref="1" drivingDir="same"/>
    <laneletType>urban</laneletType>
    <trafficSignRef ref="51"/>
  </lanelet>
  <lanelet id="3">
    <leftBound><point><x>50</x><y>3.5</y></point><point><x>100</x><y>3.5</y></point></leftBound>
    <rightBound><point><x>50</x><y>0</y></point><point><x>100</x><y>0</y></point></rightBound>
    <predecessor ref="1"/>
    <adjacentLeft ref="4" drivingDir="same"/>
    <laneletType>urban</laneletType>
  </lanelet>
  <lanelet id="4">
    <leftBound><point><x>50</x><y>7</y></point><point><x>100</x><y>7</y></point></leftBound>
    <rightBound><point><x>50</x><y>3.5</y></point><point><x>100</x><y>3.5</y></point></rightBound>
    <predecessor ref="2"/>
    <adjacentRight ref="3" drivingDir="same"/>
    <laneletType>urban</laneletType>
  </lanelet>
  <trafficSign id="50">
    <trafficSignElement><trafficSignID>274</trafficSignID><additionalValue>13.88888888888889</additionalValue></trafficSignElement>
    <virtual>false</virtual>
  </trafficSign>
  <trafficSign id="51">
    <trafficSignElement><trafficSignID>206</trafficSignID></trafficSignElement>
    <position><point><x>49</x><y>5</y></point></position>
  </trafficSign>
  <trafficLight id="60">
    <cycle>
      <cycleElement><duration>400</duration><color>green</color></cycleElement>
      <cycleElement><duration>30</duration><color>yellow</color></cycleElement>
      <timeOffset>0</timeOffset>
    </cycle>
    <position><point><x>50</x><y>0</y></point></position>
    <direction>all</direction>
    <active>true</active>
  </trafficLight>
  <intersection id="70">
    <incoming id="71"><incomingLanelet ref="1"/><successorsStraight ref="3"/></incoming>
  </intersection>
  <staticObstacle id="80">
    <type>parkedVehicle</type>
    <shape><circle><radius>1.5</radius><center><x>0.5</x><y>0</y></center></circle></shape>
    <initialState>
      <position><point><x>90</x><y>5</y></point></position>
      <orientation><exact>0</exact></orientation>
      <time><exact>0</exact></time>
    </initialState>
  </staticObstacle>
  <dynamicObstacle id="81">
    <type>car</type>
    <shape><rectangle><length>4.8</length><width>2</width></rectangle></shape>
    <initialState>
      <position><point><x>10</x><y>1.75</y></point></position>
      <orientation><exact>0</exact></orientation>
      <time><exact>0</exact></time>
      <velocity><exact>10</exact></velocity>
      <acceleration><exact>0</exact></acceleration>
      <yawRate><exact>0</exact></yawRate>
      <slipAngle><exact>0</exact></slipAngle>
    </initialState>
    <initialSignalState>
      <time><exact>0</exact></time>
      <brakingLights>false</brakingLights>
    </initialSignalState>
    <trajectory>
      <state>
        <position><point><x>10</x><y>1.75</y></point></position>
        <orientation><exact>0</exact></orientation>
        <time><exact>0</exact></time>
        <velocity><exact>10</exact></velocity>
      </state>
      <state>
        <position><point><x>11</x><y>1.75</y></point></position>
        <orientation><exact>0</exact></orientation>
        <time><exact>1</exact></time>
        <velocity><exact>10</exact></velocity>
      </state>
      <state>
        <position><point><x>12</x><y>1.75</y></point></position>
        <orientation><exact>0</exact></orientation>
        <time><exact>2</exact></time>
        <velocity><exact>10</exact></velocity>
      </state>
    </trajectory>
    <signalSeries>
      <signalState><time><exact>1</exact></time><indicatorLeft>true</indicatorLeft></signalState>
    </signalSeries>
  </dynamicObstacle>
  <dynamicObstacle id="82">
    <type>pedestrian</type>
    <shape><circle><radius>0.4</radius></circle></shape>
    <initialState>
      <position><point><x>60</x><y>8</y></point></position>
      <orientation><exact>-1.57</exact></orientation>
      <time><exact>0</exact></time>
      <velocity><exact>1.2</exact></velocity>
    </initialState>
    <occupancySet>
      <occupancy>
        <shape>
          <polygon>
            <point><x>59</x><y>6</y></point><point><x>61</x><y>6</y></point><point><x>61</x><y>8</y></point><point><x>59</x><y>8</y></point>
          </polygon>
        </shape>
        <time><exact>1</exact></time>
      </occupancy>
      <occupancy>
        <shape>
          <circle><radius>1.5</radius><center><x>60</x><y>6.5</y></center></circle>
          <rectangle><length>2</length><width>1</width><orientation>0</orientation><center><x>60</x><y>6</y></center></rectangle>
        </shape>
        <time><intervalStart>2</intervalStart><intervalEnd>3</intervalEnd></time>
      </occupancy>
    </occupancySet>
  </dynamicObstacle>
  <environmentObstacle id="83">
    <type>building</type>
    <shape><polygon><point><x>0</x><y>20</y></point><point><x>10</x><y>20</y></point><point><x>10</x><y>30</y></point></polygon></shape>
  </environmentObstacle>
  <phantomObstacle id="84">
    <occupancySet>
      <occupancy>
        <shape><circle><radius>1</radius><center><x>30</x><y>10</y></center></circle></shape>
        <time><exact>5</exact></time>
      </occupancy>
    </occupancySet>
  </phantomObstacle>
  <planningProblem id="90">
    <initialState>
      <position><point><x>5</x><y>1.75</y></point></position>
      <orientation><exact>0</exact></orientation>
      <time><exact>0</exact></time>
      <velocity><exact>10</exact></velocity>
      <acceleration><exact>0</exact></acceleration>
      <yawRate><exact>0</exact></yawRate>
      <slipAngle><exact>0</exact></slipAngle>
    </initialState>
    <goalState>
      <position>
        <lanelet ref="4"/>
        <lanelet ref="3"/>
      </position>
      <time><intervalStart>40</intervalStart><intervalEnd>60</intervalEnd></time>
    </goalState>
  </planningProblem>
  <planningProblem id="91">
    <initialState>
      <position><point><x>5</x><y>5.25</y></point></position>
      <orientation><exact>0</exact></orientation>
      <time><exact>0</exact></time>
      <velocity><exact>10</exact></velocity>
    </initialState>
    <goalState>
      <time><intervalStart>50</intervalStart><intervalEnd>50</intervalEnd></time>
    </goalState>
  </planningProblem>
</commonRoad>
