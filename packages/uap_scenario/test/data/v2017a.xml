<?xml version="1.0" encoding="UTF-8"?>
<!-- 2017a fixture: times in seconds, obstacles without initialState, goalRegion/state. -->
<commonRoad benchmarkID="ZAM_Fixture-1_1_T-1" commonRoadVersion="2017a" date="2017-02-07" timeStepSize="0.2">
   <lanelet id="10">
      <leftBound>
         <point><x>0.0</x><y>3.5</y></point>
         <point><x>50.0</x><y>3.5</y></point>
      </leftBound>
      <rightBound>
         <point><x>0.0</x><y>0.0</y></point>
         <point><x>25.0</x><y>0.0</y></point>
         <point><x>50.0</x><y>0.0</y></point>
      </rightBound>
      <successor ref="11"/>
      <speedLimit>13.4112</speedLimit>
   </lanelet>
   <lanelet id="11">
      <leftBound>
         <point><x>50.0</x><y>3.5</y></point>
         <point><x>100.0</x><y>3.5</y></point>
      </leftBound>
      <rightBound>
         <point><x>50.0</x><y>0.0</y></point>
         <point><x>100.0</x><y>0.0</y></point>
      </rightBound>
      <predecessor ref="10"/>
   </lanelet>
   <obstacle id="20">
      <role>dynamic</role>
      <type>car</type>
      <shape>
         <rectangle><length>4.5</length><width>1.8</width></rectangle>
      </shape>
      <trajectory>
         <state>
            <position><point><x>5.0</x><y>1.75</y></point></position>
            <orientation><exact>0.0</exact></orientation>
            <time><exact>0.0</exact></time>
            <velocity><exact>10.0</exact></velocity>
            <acceleration><exact>0.5</exact></acceleration>
         </state>
         <state>
            <position><point><x>7.0</x><y>1.75</y></point></position>
            <orientation><exact>0.0</exact></orientation>
            <time><exact>0.2</exact></time>
            <velocity><exact>10.1</exact></velocity>
         </state>
         <state>
            <position><point><x>9.02</x><y>1.75</y></point></position>
            <orientation><exact>0.01</exact></orientation>
            <time><exact>0.4</exact></time>
            <velocity><exact>10.2</exact></velocity>
         </state>
      </trajectory>
   </obstacle>
   <obstacle id="21">
      <role>static</role>
      <type>parkedVehicle</type>
      <shape>
         <rectangle>
            <length>4.0</length><width>2.0</width><orientation>0.1</orientation>
            <center><x>80.0</x><y>1.0</y></center>
         </rectangle>
      </shape>
   </obstacle>
   <planningProblem id="30">
      <initialState>
         <position><point><x>1.0</x><y>1.75</y></point></position>
         <orientation><exact>0.0</exact></orientation>
         <time><exact>0.0</exact></time>
         <velocity><exact>8.0</exact></velocity>
      </initialState>
      <goalRegion>
         <state>
            <position>
               <rectangle>
                  <length>10.0</length><width>3.5</width><orientation>0.0</orientation>
                  <center><x>90.0</x><y>1.75</y></center>
               </rectangle>
            </position>
            <orientation><intervalStart>-0.5</intervalStart><intervalEnd>0.5</intervalEnd></orientation>
            <time><intervalStart>1.0</intervalStart><intervalEnd>3.0</intervalEnd></time>
         </state>
      </goalRegion>
   </planningProblem>
</commonRoad>
