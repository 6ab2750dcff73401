// Writer tests: 2020a structure of the output, read -> write -> read equality, atomic writes.
#include "scenario_equal.hpp"
#include "uap_scenario/io.hpp"

#include <gtest/gtest.h>
#include <pugixml.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace uap::scenario {
namespace {

namespace fs = std::filesystem;
const std::string kData = UAP_TEST_DATA;

class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "uap_scenario_test_XXXXXX").string();
    path_ = ::mkdtemp(tmpl.data());
  }
  ~TempDir() { fs::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const fs::path& path() const { return path_; }
  [[nodiscard]] std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(path_), fs::directory_iterator{}));
  }

 private:
  fs::path path_;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class Fixtures : public ::testing::TestWithParam<std::string> {};

TEST_P(Fixtures, ReadWriteReadGivesTheSameModel) {
  const Scenario a = read_scenario(kData + "/" + GetParam());
  const std::string xml = write_scenario_string(a);
  const Scenario b = read_scenario_string(xml, GetParam() + " (rewritten)");
  EXPECT_EQ(b.version, "2020a");
  EXPECT_TRUE(testing::equal(a, b));
  // and writing again is byte-identical
  EXPECT_EQ(write_scenario_string(b), xml);
}

TEST_P(Fixtures, OutputIsStructurally2020a) {
  const Scenario sc = read_scenario(kData + "/" + GetParam());
  const std::string xml = write_scenario_string(sc);
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_string(xml.c_str()));
  const pugi::xml_node root = doc.child("commonRoad");
  ASSERT_TRUE(root);
  EXPECT_STREQ(root.attribute("commonRoadVersion").value(), "2020a");
  EXPECT_TRUE(root.attribute("author"));
  EXPECT_TRUE(root.attribute("affiliation"));
  EXPECT_TRUE(root.attribute("source"));
  EXPECT_TRUE(root.attribute("benchmarkID"));
  EXPECT_EQ(std::string(root.first_child().name()), "location");
  EXPECT_STREQ(root.child("location").child_value("geoNameId"), "-999");
  EXPECT_TRUE(root.child("scenarioTags"));
  EXPECT_FALSE(root.child("obstacle"));
  const auto integral = [](const pugi::xml_node& time) {
    for (const char* k : {"exact", "intervalStart", "intervalEnd"}) {
      if (const pugi::xml_node v = time.child(k)) {
        const std::string s = v.child_value();
        if (s.find_first_not_of("-0123456789") != std::string::npos) return false;
      }
    }
    return true;
  };
  for (const pugi::xml_node& l : root.children("lanelet")) EXPECT_FALSE(l.child("speedLimit"));
  for (const pugi::xml_node& o : root.children()) {
    const std::string n = o.name();
    if (n == "dynamicObstacle" || n == "staticObstacle") {
      ASSERT_TRUE(o.child("initialState")) << n << " " << o.attribute("id").value();
      EXPECT_FALSE(o.child("role"));
      const pugi::xml_node t0 = o.child("initialState").child("time");
      EXPECT_TRUE(integral(t0));
      int expected = std::stoi(t0.child_value("exact")) + 1;
      for (const pugi::xml_node& st : o.child("trajectory").children("state")) {
        EXPECT_TRUE(integral(st.child("time")));
        EXPECT_EQ(std::stoi(st.child("time").child_value("exact")), expected++);
      }
    }
    if (n == "planningProblem") {
      for (const pugi::xml_node& g : o.children("goalState")) {
        ASSERT_TRUE(g.child("time").child("intervalStart"));
        ASSERT_TRUE(g.child("time").child("intervalEnd"));
        EXPECT_TRUE(integral(g.child("time")));
      }
      EXPECT_FALSE(o.child("goalRegion"));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Versions, Fixtures,
                         ::testing::Values("v2017a.xml", "v2018a.xml", "v2018b.xml", "v2020a.xml"));

TEST(Writer, KeepsAttributesAndEscapes) {
  const Scenario sc = read_scenario(kData + "/v2018a.xml");
  const std::string xml = write_scenario_string(sc);
  EXPECT_NE(xml.find("author=\"A. Author\""), std::string::npos);
  EXPECT_NE(xml.find("affiliation=\"Some University &amp; Lab\""), std::string::npos);
  EXPECT_NE(xml.find("source=\"hand-crafted\""), std::string::npos);
  EXPECT_NE(xml.find("<urban/><intersection/>"), std::string::npos);
}

TEST(Writer, SpeedLimitBecomesASignAndComesBack) {
  const Scenario sc = read_scenario(kData + "/v2017a.xml");
  const std::string xml = write_scenario_string(sc);
  EXPECT_NE(xml.find("<trafficSignID>274</trafficSignID>"), std::string::npos);
  EXPECT_NE(xml.find("<additionalValue>13.4112</additionalValue>"), std::string::npos);
  const Scenario back = read_scenario_string(xml, "rewritten");
  EXPECT_DOUBLE_EQ(back.lanelet(10).speed_limit_mps.value_or(0), 13.4112);
  EXPECT_FALSE(back.lanelet(11).speed_limit_mps);
  // US benchmarks get the US sign
  const std::string us = write_scenario_string(read_scenario(kData + "/v2018b.xml"));
  EXPECT_NE(us.find("<trafficSignID>R2-1</trafficSignID>"), std::string::npos);
}

TEST(Writer, NumbersRoundTripExactly) {
  Scenario sc;
  sc.benchmark_id = "ZAM_Numbers-1_1_T-1";
  Lanelet l;
  l.id = 1;
  l.left_bound = {Vec2(0.1 + 0.2, 1.0 / 3.0), Vec2(1e-300, -6.24152924796e-05)};
  l.right_bound = {Vec2(std::nextafter(1.0, 2.0), 0), Vec2(123456789.123456789, -0.0)};
  sc.lanelets[1] = l;
  const Scenario back = read_scenario_string(write_scenario_string(sc), "numbers");
  EXPECT_TRUE(testing::equal(sc, back));
}

TEST(Writer, LargeLaneletIdsAreRestored) {
  const std::string xml = R"(<commonRoad commonRoadVersion="2018b" timeStepSize="0.1" benchmarkID="X">
    <lanelet id="5141600000">
      <leftBound><point><x>0</x><y>1</y></point><point><x>1</x><y>1</y></point></leftBound>
      <rightBound><point><x>0</x><y>0</y></point><point><x>1</x><y>0</y></point></rightBound>
      <successor ref="7"/>
    </lanelet>
    <lanelet id="7">
      <leftBound><point><x>1</x><y>1</y></point><point><x>2</x><y>1</y></point></leftBound>
      <rightBound><point><x>1</x><y>0</y></point><point><x>2</x><y>0</y></point></rightBound>
      <predecessor ref="5141600000"/>
    </lanelet></commonRoad>)";
  const Scenario sc = read_scenario_string(xml, "large.xml");
  ASSERT_EQ(sc.lanelet_file_ids.size(), 1u);
  EXPECT_EQ(sc.lanelet_file_ids.at(-1), 5141600000LL);
  EXPECT_EQ(sc.lanelet(7).predecessors, std::vector<int>{-1});
  const std::string out = write_scenario_string(sc);
  EXPECT_NE(out.find("<lanelet id=\"5141600000\">"), std::string::npos);
  EXPECT_NE(out.find("<predecessor ref=\"5141600000\"/>"), std::string::npos);
  EXPECT_TRUE(testing::equal(sc, read_scenario_string(out, "large rewritten")));
}

TEST(Writer, WritesAtomicallyAndLeavesNoTemporaryFile) {
  TempDir dir;
  const fs::path out = dir.path() / "out.xml";
  const Scenario sc = read_scenario(kData + "/v2020a.xml");
  write_scenario(sc, out);
  EXPECT_EQ(dir.entries(), 1u);
  EXPECT_TRUE(testing::equal(sc, read_scenario(out)));
  // overwriting replaces the whole file
  Scenario other = sc;
  other.benchmark_id = "DEU_Other-1_1_T-1";
  write_scenario(other, out);
  EXPECT_EQ(dir.entries(), 1u);
  EXPECT_EQ(read_scenario(out).benchmark_id, "DEU_Other-1_1_T-1");
}

TEST(Writer, FailureLeavesTheOldFileIntact) {
  TempDir dir;
  const fs::path out = dir.path() / "keep.xml";
  write_scenario(read_scenario(kData + "/v2018b.xml"), out);
  const std::string before = slurp(out);
  Scenario bad = read_scenario(kData + "/v2018b.xml");
  bad.tags.push_back("not a name");
  EXPECT_THROW(write_scenario(bad, out), ScenarioError);
  EXPECT_EQ(slurp(out), before);
  EXPECT_EQ(dir.entries(), 1u);
}

TEST(Writer, UnwritablePlaceNamesTheFile) {
  const fs::path out = "/nonexistent-dir-for-uap-test/x.xml";
  try {
    write_scenario(read_scenario(kData + "/v2018b.xml"), out);
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir-for-uap-test/x.xml"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace uap::scenario
