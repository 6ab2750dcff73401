<?xml version="1.0" encoding="UTF-8"?>
<!-- dynamicObstacle 7 lacks its required <shape> -->
<commonRoad timeStepSize="0.1" commonRoadVersion="2020a" benchmarkID="ZAM_BadInput-1_1_T-1" author="UAP" affiliation="UAP" source="hand-written" date="2026-12-21">
  <lanelet id="1">
    <leftBound><point><x>0</x><y>1.75</y></point><point><x>100</x><y>1.75</y></point></leftBound>
    <rightBound><point><x>0</x><y>-1.75</y></point><point><x>100</x><y>-1.75</y></point></rightBound>
  </lanelet>
  <dynamicObstacle id="7">
    <type>car</type>
    <initialState>
      <position><point><x>40</x><y>0</y></point></position>
      <orientation><exact>0</exact></orientation>
      <time><exact>0</exact></time>
      <velocity><exact>10</exact></velocity>
    </initialState>
    <trajectory>
      <state>
        <position><point><x>41</x><y>0</y></point></position>
        <orientation><exact>0</exact></orientation>
        <time><exact>1</exact></time>
        <velocity><exact>10</exact></velocity>
      </state>
      <state>
        <position><point><x>42</x><y>0</y></point></position>
        <orientation><exact>0</exact></orientation>
        <time><exact>2</exact></time>
        <velocity><exact>10</exact></velocity>
      </state>
    </trajectory>
  </dynamicObstacle>
  <planningProblem id="100">
    <initialState>
      <position><point><x>5</x><y>0</y></point></position>
      <orientation><exact>0</exact></orientation>
      <time><exact>0</exact></time>
      <velocity><exact>8</exact></velocity>
      <yawRate><exact>0</exact></yawRate>
      <slipAngle><exact>0</exact></slipAngle>
    </initialState>
    <goalState>
      <position><rectangle><length>10</length><width>3.5</width><orientation>0</orientation><center><x>90</x><y>0</y></center></rectangle></position>
      <time><intervalStart>20</intervalStart><intervalEnd>120</intervalEnd></time>
    </goalState>
  </planningProblem>
</commonRoad>
