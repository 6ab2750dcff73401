<?xml version='1.0' encoding='UTF-8'?>
<commonRoad author="A. Author" affiliation="Some University &amp; Lab" benchmarkID="DEU_Fixture-2_1_T-1" commonRoadVersion="2018a" date="2018-03-01" source="hand-crafted" tags="urban intersection" timeStepSize="0.1">
  <lanelet id="1">
    <leftBound><point><x>0</x><y>4</y></point><point><x>30</x><y>4</y></point></leftBound>
    <rightBound><point><x>0</x><y>0</y></point><point><x>30</x><y>0</y></point></rightBound>
  </lanelet>
  <obstacle id="2">
    <role>dynamic</role>
    <type>bicycle</type>
    <shape><circle><radius>0.9</radius></circle></shape>
    <trajectory>
      <state>
        <position><point><x>1</x><y>2</y></point></position>
        <orientation><exact>0</exact></orientation>
        <time><exact>0.5</exact></time>
        <velocity><exact>4</exact></velocity>
      </state>
      <state>
        <position><point><x>1.4</x><y>2</y></point></position>
        <orientation><exact>0</exact></orientation>
        <time><exact>0.6000000000000001</exact></time>
        <velocity><exact>4</exact></velocity>
      </state>
    </trajectory>
  </obstacle>
  <obstacle id="3">
    <role>static</role>
    <type>unknown</type>
    <shape>
      <polygon>
        <point><x>10</x><y>0</y></point><point><x>12</x><y>0</y></point><point><x>12</x><y>1</y></point>
        <point><x>10</x><y>1</y></point>
      </polygon>
    </shape>
  </obstacle>
  <planningProblem id="4">
    <initialState>
      <position><point><x>2</x><y>2</y></point></position>
      <orientation><exact>0</exact></orientation>
      <time><exact>0</exact></time>
      <velocity><exact>5</exact></velocity>
    </initialState>
    <goalState>
      <position>
        <circle><radius>2</radius><center><x>25</x><y>2</y></center></circle>
      </position>
      <time><intervalStart>1.5</intervalStart><intervalEnd>2.5</intervalEnd></time>
      <velocity><intervalStart>0</intervalStart><intervalEnd>8</intervalEnd></velocity>
    </goalState>
    <goalState>
      <position>
        <polygon>
          <point><x>20</x><y>0</y></point><point><x>22</x><y>0</y></point><point><x>22</x><y>4</y></point>
        </polygon>
      </position>
      <time><intervalStart>0.0</intervalStart><intervalEnd>5.0</intervalEnd></time>
    </goalState>
  </planningProblem>
</commonRoad>
