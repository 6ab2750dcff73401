<commonRoad timeStepSize="0.1" commonRoadVersion="2018b" author="B. Author" affiliation="TUM" source="NGSIM" tags="highway multi_lane" benchmarkID="USA_Fixture-3_1_T-1" date="2019-01-01">
  <lanelet id="100">
    <leftBound><point><x>-1.5e1</x><y>3.7</y></point><point><x>1.5E2</x><y>3.7</y></point></leftBound>
    <rightBound><point><x>-15</x><y>0</y></point><point><x>150</x><y>0</y></point></rightBound>
    <adjacentLeft ref="101" drivingDir="opposite"/>
    <speedLimit>22.352</speedLimit>
  </lanelet>
  <lanelet id="101">
    <leftBound><point><x>150</x><y>7.4</y></point><point><x>-15</x><y>7.4</y></point></leftBound>
    <rightBound><point><x>150</x><y>3.7</y></point><point><x>-15</x><y>3.7</y></point></rightBound>
    <adjacentLeft ref="100" drivingDir="opposite"/>
  </lanelet>
  <obstacle id="200">
    <role>dynamic</role>
    <type>truck</type>
    <shape><rectangle><length>12</length><width>2.5</width></rectangle></shape>
    <initialState>
      <position>
        <rectangle><length>2</length><width>1</width><orientation>0</orientation><center><x>10</x><y>1.8</y></center></rectangle>
      </position>
      <orientation><intervalStart>-0.1</intervalStart><intervalEnd>0.3</intervalEnd></orientation>
      <time><exact>0</exact></time>
      <velocity><intervalStart>20</intervalStart><intervalEnd>22</intervalEnd></velocity>
      <acceleration><exact>-6.24152924796e-05</exact></acceleration>
    </initialState>
    <trajectory>
      <state>
        <position><point><x>12.1</x><y>1.8</y></point></position>
        <orientation><exact>0.1</exact></orientation>
        <time><exact>1</exact></time>
        <velocity><exact>21</exact></velocity>
        <yawRate><exact>0.01</exact></yawRate>
        <slipAngle><exact>0</exact></slipAngle>
      </state>
      <state>
        <position><point><x>14.2</x><y>1.8</y></point></position>
        <orientation><exact>0.1</exact></orientation>
        <time><exact>2</exact></time>
        <velocity><exact>21</exact></velocity>
      </state>
    </trajectory>
  </obstacle>
  <obstacle id="201">
    <role>static</role>
    <type>parkedVehicle</type>
    <shape><rectangle><length>4</length><width>2</width></rectangle></shape>
    <initialState>
      <position><point><x>100</x><y>5.5</y></point></position>
      <orientation><exact>3.14</exact></orientation>
      <time><exact>0</exact></time>
    </initialState>
  </obstacle>
  <planningProblem id="300">
    <initialState>
      <position><point><x>0</x><y>1.85</y></point></position>
      <orientation><exact>0</exact></orientation>
      <time><exact>0</exact></time>
      <velocity><exact>20</exact></velocity>
      <yawRate><exact>0</exact></yawRate>
      <slipAngle><exact>0</exact></slipAngle>
    </initialState>
    <goalState>
      <position><lanelet ref="100"/></position>
      <time><intervalStart>30</intervalStart><intervalEnd>31</intervalEnd></time>
      <velocity><intervalStart>0.0000</intervalStart><intervalEnd>18.1298</intervalEnd></velocity>
    </goalState>
  </planningProblem>
</commonRoad>
