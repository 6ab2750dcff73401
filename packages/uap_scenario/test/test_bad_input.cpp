// Bad input: every error is a ScenarioError naming the file, the element (id and line) and the
// problem.
#include "uap_scenario/io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>

namespace uap::scenario {
namespace {

const std::string kLaneletOk = R"(
  <lanelet id="1">
    <leftBound><point><x>0</x><y>3</y></point><point><x>10</x><y>3</y></point></leftBound>
    <rightBound><point><x>0</x><y>0</y></point><point><x>10</x><y>0</y></point></rightBound>
  </lanelet>)";

std::string doc(const std::string& body, const std::string& root_attrs = R"(commonRoadVersion="2020a" timeStepSize="0.1")") {
  return "<?xml version=\"1.0\"?>\n<commonRoad benchmarkID=\"ZAM_Bad-1_1_T-1\" " + root_attrs + ">" + body +
         "\n</commonRoad>\n";
}

std::string dynamic_obstacle(const std::string& inner) {
  return R"(
  <dynamicObstacle id="7">
    <type>car</type>
    <shape><rectangle><length>4</length><width>2</width></rectangle></shape>)" +
         inner + "\n  </dynamicObstacle>";
}

const std::string kStateOk = R"(
    <initialState>
      <position><point><x>1</x><y>1</y></point></position>
      <orientation><exact>0</exact></orientation>
      <time><exact>0</exact></time>
      <velocity><exact>1</exact></velocity>
    </initialState>)";

// Reads `xml` as file `bad.xml` and checks that the message holds every expected part.
void expect_error(const std::string& xml, std::initializer_list<std::string> parts) {
  try {
    (void)read_scenario_string(xml, "bad.xml");
    ADD_FAILURE() << "no ScenarioError for:\n" << xml;
  } catch (const ScenarioError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("bad.xml: ", 0), 0u) << msg;
    for (const std::string& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
  }
}

TEST(BadInput, MalformedXmlGivesTheLine) {
  // truncated in the middle of the second lanelet, line 9
  std::string xml = doc(kLaneletOk + kLaneletOk);
  xml.resize(xml.find("<rightBound", xml.find("<lanelet", xml.find("<lanelet") + 1)));
  expect_error(xml, {"malformed XML", "line "});
  expect_error("<commonRoad commonRoadVersion=\"2020a\" timeStepSize=\"0.1\">\n<lanelet id=\"1\">\n</lanlet>\n</commonRoad>",
               {"line 3", "malformed XML"});
}

TEST(BadInput, EmptyOrPlainTextIsNotACommonRoadFile) {
  expect_error("", {"the file is empty", "not a CommonRoad file"});
  expect_error("<?xml version=\"1.0\"?>\n", {"no XML element", "not a CommonRoad file"});
  try {
    (void)read_scenario_string("a few notes\nin plain text\n", "notes.xml");
    ADD_FAILURE() << "no ScenarioError for plain text";
  } catch (const ScenarioError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("notes.xml: no XML element in the file"), std::string::npos) << msg;
    EXPECT_EQ(msg.find("truncated"), std::string::npos) << "nothing was cut short: " << msg;
  }
}

TEST(BadInput, FolderIsNotAFile) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "uap_bad_input_folder.xml";
  std::filesystem::create_directories(dir);
  try {
    (void)read_scenario(dir);
    ADD_FAILURE() << "no ScenarioError for a folder";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("is a folder, not a CommonRoad file"), std::string::npos) << e.what();
  }
  std::filesystem::remove(dir);
}

TEST(BadInput, NoLaneletIsNoRoad) {
  expect_error(doc(dynamic_obstacle(kStateOk)), {"commonRoad (line 2)", "no <lanelet>: the road network is empty"});
}

TEST(BadInput, SelfIntersectingPolygon) {
  const std::string bow_tie = R"(
  <dynamicObstacle id="7">
    <type>car</type>
    <shape><polygon><point><x>-2</x><y>-1</y></point><point><x>2</x><y>1</y></point><point><x>2</x><y>-1</y></point><point><x>-2</x><y>1</y></point></polygon></shape>)" +
                              kStateOk + "\n  </dynamicObstacle>";
  expect_error(doc(kLaneletOk + bow_tie), {"dynamicObstacle 7", "shape/polygon", "edges 1 and 3 cross: the polygon intersects itself"});
  // A closed outline (the first point repeated) and a square are fine.
  const std::string square = R"(
  <dynamicObstacle id="7">
    <type>car</type>
    <shape><polygon><point><x>-2</x><y>-1</y></point><point><x>2</x><y>-1</y></point><point><x>2</x><y>1</y></point><point><x>-2</x><y>1</y></point><point><x>-2</x><y>-1</y></point></polygon></shape>)" +
                             kStateOk + "\n  </dynamicObstacle>";
  EXPECT_NO_THROW((void)read_scenario_string(doc(kLaneletOk + square), "square.xml"));
}

TEST(BadInput, WrongRootElement) { expect_error("<scenario/>", {"scenario", "expected <commonRoad>"}); }

TEST(BadInput, RootAttributes) {
  expect_error(doc(kLaneletOk, R"(timeStepSize="0.1")"), {"commonRoad (line 2)", "missing attribute commonRoadVersion"});
  expect_error(doc(kLaneletOk, R"(commonRoadVersion="2020a")"), {"commonRoad", "missing attribute timeStepSize"});
  expect_error(doc(kLaneletOk, R"(commonRoadVersion="2020a" timeStepSize="0")"), {"timeStepSize 0 is not positive"});
  expect_error(doc(kLaneletOk, R"(commonRoadVersion="2020a" timeStepSize="-0.1")"), {"timeStepSize -0.1 is not positive"});
  expect_error(doc(kLaneletOk, R"(commonRoadVersion="2020a" timeStepSize="0.1s")"), {"'0.1s' is not a number"});
  expect_error(doc(kLaneletOk, R"(commonRoadVersion="2019x" timeStepSize="0.1")"), {"unknown commonRoadVersion '2019x'"});
}

TEST(BadInput, LaneletMissingBound) {
  expect_error(doc(R"(
  <lanelet id="12">
    <rightBound><point><x>0</x><y>0</y></point><point><x>10</x><y>0</y></point></rightBound>
  </lanelet>)"),
               {"lanelet 12 (line 3)", "missing <leftBound>"});
}

TEST(BadInput, BoundWithOnePoint) {
  expect_error(doc(R"(
  <lanelet id="12">
    <leftBound><point><x>0</x><y>3</y></point></leftBound>
    <rightBound><point><x>0</x><y>0</y></point><point><x>10</x><y>0</y></point></rightBound>
  </lanelet>)"),
               {"lanelet 12 (line 3)", "leftBound (line 4)", "has 1 point, needs at least 2"});
}

TEST(BadInput, PointWithoutCoordinate) {
  expect_error(doc(R"(
  <lanelet id="12">
    <leftBound><point><x>0</x></point><point><x>10</x><y>3</y></point></leftBound>
    <rightBound><point><x>0</x><y>0</y></point><point><x>10</x><y>0</y></point></rightBound>
  </lanelet>)"),
               {"lanelet 12", "leftBound/point", "missing <y>"});
}

TEST(BadInput, NonFiniteAndGarbageNumbers) {
  for (const std::string bad : {"NaN", "nan", "inf", "-Infinity", "1e999"}) {
    expect_error(doc(R"(
  <lanelet id="3">
    <leftBound><point><x>)" + bad + R"(</x><y>3</y></point><point><x>10</x><y>3</y></point></leftBound>
    <rightBound><point><x>0</x><y>0</y></point><point><x>10</x><y>0</y></point></rightBound>
  </lanelet>)"),
                 {"lanelet 3", "leftBound/point/x (line 4)", "'" + bad + "' is not a finite number"});
  }
  for (const std::string bad : {"1.5abc", "1,5", "0x10", "", "1 2"}) {
    expect_error(doc(R"(
  <lanelet id="3">
    <leftBound><point><x>)" + bad + R"(</x><y>3</y></point><point><x>10</x><y>3</y></point></leftBound>
    <rightBound><point><x>0</x><y>0</y></point><point><x>10</x><y>0</y></point></rightBound>
  </lanelet>)"),
                 {"lanelet 3", "leftBound/point/x", bad.empty() ? "empty number" : "'" + bad + "' is not a number"});
  }
}

TEST(BadInput, NumbersWithSpacesAndSignsAreFine) {
  EXPECT_NO_THROW((void)read_scenario_string(doc(R"(
  <lanelet id="3">
    <leftBound><point><x> +1.0E+1 </x><y>
      3</y></point><point><x>-0.0000</x><y>.5</y></point></leftBound>
    <rightBound><point><x>0</x><y>0</y></point><point><x>10</x><y>0</y></point></rightBound>
  </lanelet>)"),
                                               "ok.xml"));
}

TEST(BadInput, StateWithoutPositionOrTime) {
  expect_error(doc(dynamic_obstacle(R"(
    <initialState>
      <orientation><exact>0</exact></orientation>
      <time><exact>0</exact></time>
    </initialState>)")),
               {"dynamicObstacle 7 (line 3)", "initialState (line 6)", "missing <position>"});
  expect_error(doc(dynamic_obstacle(R"(
    <initialState>
      <position><point><x>1</x><y>1</y></point></position>
      <orientation><exact>0</exact></orientation>
    </initialState>)")),
               {"dynamicObstacle 7", "initialState", "missing <time>"});
  expect_error(doc(dynamic_obstacle(kStateOk + R"(
    <trajectory><state><orientation><exact>0</exact></orientation><time><exact>1</exact></time></state></trajectory>)")),
               {"dynamicObstacle 7", "trajectory/state (line 12)", "missing <position>"});
}

TEST(BadInput, ValueWithoutExactOrInterval) {
  expect_error(doc(dynamic_obstacle(R"(
    <initialState>
      <position><point><x>1</x><y>1</y></point></position>
      <orientation><value>0</value></orientation>
      <time><exact>0</exact></time>
    </initialState>)")),
               {"dynamicObstacle 7", "initialState/orientation", "needs <exact> or <intervalStart> and <intervalEnd>"});
}

TEST(BadInput, NonIntegerTimeStepIn2020a) {
  expect_error(doc(dynamic_obstacle(R"(
    <initialState>
      <position><point><x>1</x><y>1</y></point></position>
      <time><exact>0.5</exact></time>
    </initialState>)")),
               {"dynamicObstacle 7", "initialState/time", "time step 0.5 is not an integer"});
}

TEST(BadInput, TrajectoryGoingBackInTime) {
  const std::string st = R"(<state><position><point><x>1</x><y>1</y></point></position><time><exact>T</exact></time></state>)";
  std::string traj = "\n    <trajectory>" + st + st + "</trajectory>";
  traj.replace(traj.find('T'), 1, "3");
  traj.replace(traj.find('T'), 1, "2");
  expect_error(doc(dynamic_obstacle(kStateOk + traj)), {"dynamicObstacle 7", "trajectory/state", "time step 2 does not follow time step 3"});
}

TEST(BadInput, RectangleWithoutLength) {
  expect_error(doc(R"(
  <staticObstacle id="9">
    <type>parkedVehicle</type>
    <shape><rectangle><width>2</width></rectangle></shape>
  </staticObstacle>)"),
               {"staticObstacle 9 (line 3)", "shape/rectangle (line 5)", "missing <length>"});
  expect_error(doc(R"(
  <staticObstacle id="9">
    <type>parkedVehicle</type>
    <shape><circle><radius>-1</radius></circle></shape>
  </staticObstacle>)"),
               {"staticObstacle 9", "shape/circle", "radius must be positive"});
  expect_error(doc(R"(
  <staticObstacle id="9">
    <type>parkedVehicle</type>
    <shape><polygon><point><x>0</x><y>0</y></point><point><x>1</x><y>0</y></point></polygon></shape>
  </staticObstacle>)"),
               {"staticObstacle 9", "shape/polygon", "has 2 points, needs at least 3"});
  expect_error(doc(R"(
  <staticObstacle id="9">
    <type>parkedVehicle</type>
    <shape></shape>
  </staticObstacle>)"),
               {"staticObstacle 9", "shape", "has no rectangle, circle or polygon"});
}

TEST(BadInput, ObstacleTypeOutsideTheVocabulary) {
  const std::string xml = doc(R"(
  <dynamicObstacle id="7">
    <type>spaceship</type>
    <shape><rectangle><length>4</length><width>2</width></rectangle></shape>)" +
                              kStateOk + "\n  </dynamicObstacle>");
  expect_error(xml, {"dynamicObstacle 7 (line 3)", "type (line 4)", "obstacle type 'spaceship' is not in the CommonRoad vocabulary"});
  std::string unknown = xml;
  unknown.replace(unknown.find("spaceship"), 9, "unknown");
  unknown.insert(unknown.find("\n  <dynamicObstacle"), kLaneletOk);  // a scenario needs a road
  EXPECT_NO_THROW((void)read_scenario_string(unknown, "unknown.xml"));
}

TEST(BadInput, OldObstacleRole) {
  expect_error(doc(R"(
  <obstacle id="4">
    <role>flying</role>
    <type>car</type>
    <shape><rectangle><length>4</length><width>2</width></rectangle></shape>
  </obstacle>)",
                   R"(commonRoadVersion="2018b" timeStepSize="0.1")"),
               {"obstacle 4", "role", "role 'flying' is neither 'static' nor 'dynamic'"});
  expect_error(doc(R"(
  <obstacle id="4">
    <type>car</type>
    <shape><rectangle><length>4</length><width>2</width></rectangle></shape>
  </obstacle>)",
                   R"(commonRoadVersion="2018b" timeStepSize="0.1")"),
               {"obstacle 4", "missing <role>"});
}

TEST(BadInput, DanglingLaneletReferences) {
  const auto lanelet = [](const std::string& extra) {
    return R"(
  <lanelet id="12">
    <leftBound><point><x>0</x><y>3</y></point><point><x>10</x><y>3</y></point></leftBound>
    <rightBound><point><x>0</x><y>0</y></point><point><x>10</x><y>0</y></point></rightBound>
    )" + extra + R"(
  </lanelet>)";
  };
  expect_error(doc(lanelet(R"(<successor ref="99"/>)")), {"lanelet 12 (line 3)", "successor (line 6)", "successor ref 99 names no lanelet"});
  expect_error(doc(lanelet(R"(<predecessor ref="98"/>)")), {"lanelet 12", "predecessor ref 98 names no lanelet"});
  expect_error(doc(lanelet(R"(<adjacentLeft ref="97" drivingDir="same"/>)")), {"lanelet 12", "adjacentLeft ref 97 names no lanelet"});
  expect_error(doc(lanelet(R"(<adjacentRight ref="96" drivingDir="opposite"/>)")), {"lanelet 12", "adjacentRight ref 96 names no lanelet"});
  expect_error(doc(lanelet(R"(<adjacentRight ref="12" drivingDir="sideways"/>)")), {"lanelet 12", "drivingDir 'sideways'"});
  expect_error(doc(lanelet(R"(<successor/>)")), {"lanelet 12", "successor", "missing attribute ref"});
  expect_error(doc(lanelet(R"(<successor ref="x1"/>)")), {"lanelet 12", "ref 'x1' is not an integer"});
  expect_error(doc(lanelet("") + lanelet("")), {"lanelet 12", "duplicate lanelet id"});
  // a forward reference is fine
  EXPECT_NO_THROW((void)read_scenario_string(doc(lanelet(R"(<successor ref="1"/>)") + kLaneletOk), "fwd.xml"));
}

TEST(BadInput, DanglingGoalLanelet) {
  expect_error(doc(kLaneletOk + R"(
  <planningProblem id="5">)" + kStateOk + R"(
    <goalState>
      <position><lanelet ref="1"/><lanelet ref="404"/></position>
      <time><intervalStart>0</intervalStart><intervalEnd>10</intervalEnd></time>
    </goalState>
  </planningProblem>)"),
               {"planningProblem 5", "goalState/position/lanelet", "goal lanelet ref 404 names no lanelet"});
}

TEST(BadInput, GoalWithoutTimeOrWithReversedInterval) {
  expect_error(doc(kLaneletOk + R"(
  <planningProblem id="5">)" + kStateOk + R"(
    <goalState>
      <position><lanelet ref="1"/></position>
    </goalState>
  </planningProblem>)"),
               {"planningProblem 5", "goalState", "missing <time>"});
  expect_error(doc(kLaneletOk + R"(
  <planningProblem id="5">)" + kStateOk + R"(
    <goalState>
      <time><intervalStart>10</intervalStart><intervalEnd>0</intervalEnd></time>
    </goalState>
  </planningProblem>)"),
               {"planningProblem 5", "goalState/time", "intervalStart is greater than intervalEnd"});
  expect_error(doc(kLaneletOk + R"(
  <planningProblem id="5">)" + kStateOk + R"(
    <goalState>
      <position></position>
      <time><intervalStart>0</intervalStart><intervalEnd>10</intervalEnd></time>
    </goalState>
  </planningProblem>)"),
               {"planningProblem 5", "goalState/position", "has no shape and no lanelet reference"});
}

TEST(BadInput, MissingIdAndPlanningProblemState) {
  expect_error(doc(R"(
  <lanelet>
    <leftBound><point><x>0</x><y>3</y></point><point><x>10</x><y>3</y></point></leftBound>
  </lanelet>)"),
               {"lanelet (line 3)", "missing attribute id"});
  expect_error(doc(kLaneletOk + R"(
  <planningProblem id="5">
    <goalState><time><intervalStart>0</intervalStart><intervalEnd>10</intervalEnd></time></goalState>
  </planningProblem>)"),
               {"planningProblem 5", "missing <initialState>"});
}

TEST(BadInput, FileErrorsNameTheFileAndLine) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "uap_bad_input_test.xml";
  {
    std::ofstream out(file);
    out << doc(R"(
  <lanelet
     id="12">
    <leftBound><point><x>0</x><y>3</y></point><point><x>1e</x><y>3</y></point></leftBound>
  </lanelet>)");
  }
  try {
    (void)read_scenario(file);
    ADD_FAILURE() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(file.string() + ": lanelet 12 (line 3): leftBound/point/x (line 5): '1e' is not a number"),
              std::string::npos)
        << msg;
  }
  std::filesystem::remove(file);
}

TEST(BadInput, MissingFileNamesIt) {
  try {
    (void)read_scenario("/nonexistent/uap/scenario.xml");
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/uap/scenario.xml"), std::string::npos);
  }
}

}  // namespace
}  // namespace uap::scenario
