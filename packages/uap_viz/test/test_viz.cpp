// The shared view's transform and the pictures written through it.
#include "uap_scenario/io.hpp"
#include "uap_viz/scene_render.hpp"
#include "view.hpp"

#include <gtest/gtest.h>

#include <cairomm/surface.h>

#include <cmath>
#include <cstdlib>
#include <utility>
#include <vector>
#include <filesystem>
#include <unistd.h>

namespace uap::viz {
namespace {

namespace fs = std::filesystem;

TEST(Axes, RoundTicksAreMultiplesOfOneTwoOrFiveTimesAPowerOfTen) {
  for (const auto& [lo, hi] : {std::pair{0.0, 7.3}, {0.0, 0.043}, {0.0, 12.6}, {0.0, 1234.0}, {-3.0, 3.0}}) {
    const std::vector<double> t = round_ticks(lo, hi, 6);
    ASSERT_GE(t.size(), 2u) << lo << " " << hi;
    ASSERT_LE(t.size(), 6u) << lo << " " << hi;
    const double step = t[1] - t[0];
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-12));
    EXPECT_TRUE(std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 || std::abs(mantissa - 5) < 1e-9)
        << "step " << step;
    for (const double x : t) {
      EXPECT_NEAR(x / step, std::round(x / step), 1e-9);
      EXPECT_GE(x, lo - 1e-12);
      EXPECT_LE(x, hi + 1e-12);
    }
    EXPECT_LT(hi - t.back(), step + 1e-12);  // the last tick is within a step of the top
  }
  EXPECT_EQ(round_ticks(0.0, 7.3, 6), (std::vector<double>{0, 2, 4, 6}));
  EXPECT_EQ(tick_label(0.25, 0.05), "0.25");
  EXPECT_EQ(tick_label(10.0, 5.0), "10");
  EXPECT_EQ(tick_label(1.5, 0.5), "1.5");
  EXPECT_EQ(tick_label(5e-5, 5e-5), "5e-05");
  EXPECT_EQ(tick_label(-0.0, 0.1), "0.0");
}

TEST(Axes, TheScaleBarIsTheLongestRoundLengthThatFits) {
  EXPECT_DOUBLE_EQ(scale_bar_m(10.0, 120.0), 10.0);  // 10 px/m: 10 m = 100 px, 20 m would be 200 px
  EXPECT_DOUBLE_EQ(scale_bar_m(2.0, 120.0), 50.0);
  EXPECT_DOUBLE_EQ(scale_bar_m(0.5, 120.0), 200.0);
  EXPECT_DOUBLE_EQ(scale_bar_m(40.0, 120.0), 2.0);
}

TEST(Axes, AnIdenticalSeriesIsFoundToBeDrawnDashed) {
  const Series a{{0, 0.1, 0.2}, {1, 2, 3}}, b{{0, 0.1, 0.2}, {1, 2, 3.0001}};
  const std::vector<Series> s{a, b, a};
  EXPECT_EQ(identical_series(s, 0), -1);
  EXPECT_EQ(identical_series(s, 1), -1);
  EXPECT_EQ(identical_series(s, 2), 0);
}

TEST(View, FitMapsTheGrownBoxBelowTheTitleWithYUp) {
  // 100 m x 50 m, 5 m margin each side: 110 x 60 m into at most 1100 x 1200 px -> 10 px/m.
  const View v = View::fit(0.0, 0.0, 100.0, 50.0, 1100, 1200, 5.0, 28);
  EXPECT_DOUBLE_EQ(v.scale(), 10.0);
  EXPECT_EQ(v.width(), 1100);
  EXPECT_EQ(v.height(), 600 + 28);
  EXPECT_DOUBLE_EQ(v.px(-5.0), 0.0);    // left edge of the margin
  EXPECT_DOUBLE_EQ(v.px(105.0), 1100.0);
  EXPECT_DOUBLE_EQ(v.py(55.0), 28.0);   // top of the map sits under the title band
  EXPECT_DOUBLE_EQ(v.py(-5.0), 628.0);
  EXPECT_GT(v.py(0.0), v.py(10.0));     // y grows upwards in the world, downwards in the picture
}

TEST(View, FitClampsTheScaleForHugeAndTinyMaps) {
  EXPECT_DOUBLE_EQ(View::fit(0, 0, 1e6, 1e6, 800, 600, 5.0, 0).scale(), 0.05);
  EXPECT_DOUBLE_EQ(View::fit(0, 0, 0.1, 0.1, 800, 600, 1.0, 0).scale(), 40.0);
}

TEST(View, CentredPutsTheWorldPointInTheMiddle) {
  const View v = View::centred(300.0, -20.0, 4.0, 1200, 800);
  EXPECT_DOUBLE_EQ(v.px(300.0), 600.0);
  EXPECT_DOUBLE_EQ(v.py(-20.0), 400.0);
  EXPECT_DOUBLE_EQ(v.px(310.0), 640.0);
  EXPECT_DOUBLE_EQ(v.py(-10.0), 360.0);
}

TEST(SceneRender, PaintsTheRoadWhereTheLaneletIs) {
  const fs::path file = fs::path(UAP_REPO_ROOT) / "scenarios" / "samples" / "ZAM_UAPSample-1_1_T-1.xml";
  const scenario::Scenario sc = scenario::read_scenario(file);
  const fs::path out = fs::temp_directory_path() / ("uap_viz_scene_" + std::to_string(::getpid()) + ".png");
  RenderOptions o;
  o.draw_route = false;
  render_scenario(sc, out, o);
  const auto img = Cairo::ImageSurface::create_from_png(out.string());
  EXPECT_LE(img->get_width(), o.max_width_px);
  EXPECT_LE(img->get_height(), o.max_height_px + 28);
  img->flush();
  const unsigned char* data = img->get_data();
  const int stride = img->get_stride();
  // Count road-grey pixels: a rendered road has many; an empty picture has none.
  int grey = 0;
  for (int y = 0; y < img->get_height(); ++y) {
    for (int x = 0; x < img->get_width(); ++x) {
      const unsigned char* px = data + y * stride + 4 * x;  // BGRA
      if (std::abs(px[0] - 219) <= 1 && std::abs(px[1] - 219) <= 1 && std::abs(px[2] - 219) <= 1) ++grey;
    }
  }
  EXPECT_GT(grey, img->get_width() * img->get_height() / 50) << "road surface missing";
  fs::remove(out);
}

TEST(SceneRender, RejectsAnUnknownFormatBeforeWriting) {
  const fs::path file = fs::path(UAP_REPO_ROOT) / "scenarios" / "samples" / "ZAM_UAPSample-1_1_T-1.xml";
  const scenario::Scenario sc = scenario::read_scenario(file);
  const fs::path out = fs::temp_directory_path() / "uap_viz_scene.gif";
  EXPECT_THROW(render_scenario(sc, out, RenderOptions{}), std::invalid_argument);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace uap::viz
