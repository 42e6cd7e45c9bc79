// bench/plot: the power-law fit on log-log axes (exact power laws and a hand-computed R^2), the
// label placement that never overlaps, and the log-log SVG (its legend states the fit).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "bench/plot.h"

using namespace tt;

TEST(PowerFit, ExactPowerLawsComeBackExactly) {
  const std::vector<double> n = {10, 100, 1000, 1e4, 1e5};
  for (const auto& [c, k] :
       std::vector<std::pair<double, double>>{{3, 2}, {0.5, -0.75}, {7e-3, 1.0}, {2, 0}}) {
    std::vector<double> y;
    for (double x : n) y.push_back(c * std::pow(x, k));
    const plot::PowerFit f = plot::fitPowerLaw(n, y);
    EXPECT_EQ(f.points, 5);
    EXPECT_NEAR(f.exponent, k, 1e-12) << c << " N^" << k;
    EXPECT_NEAR(f.coefficient / c, 1.0, 1e-10) << c << " N^" << k;
    if (k != 0)
      EXPECT_NEAR(f.r2, 1.0, 1e-12) << c << " N^" << k;
    else
      EXPECT_TRUE(std::isnan(f.r2));  // constant y: nothing to explain
  }
}

TEST(PowerFit, HandComputedExponentAndR2) {
  // log2: a = {0, 1, 2}, b = {0, 2, 3}. Slope 1.5, intercept 1/6; residuals -1/6, 1/3, -1/6, so
  // SSres = 1/6; SStot = 14/3 about the mean 5/3; R^2 = 1 - (1/6)/(14/3) = 27/28.
  const plot::PowerFit f = plot::fitPowerLaw({1, 2, 4}, {1, 4, 8});
  EXPECT_NEAR(f.exponent, 1.5, 1e-12);
  EXPECT_NEAR(f.coefficient, std::pow(2.0, 1.0 / 6.0), 1e-12);
  EXPECT_NEAR(f.r2, 27.0 / 28.0, 1e-12);
}

TEST(PowerFit, LeavesOutWhatALogCannotTake) {
  // Zero, negative and NaN pairs are not points; what is left is an exact N^1.
  const plot::PowerFit f =
      plot::fitPowerLaw({0, 10, -5, 100, 1000, 50}, {1, 20, 3, 200, 2000, NAN});
  EXPECT_EQ(f.points, 3);
  EXPECT_NEAR(f.exponent, 1.0, 1e-12);
  EXPECT_NEAR(f.coefficient, 2.0, 1e-12);
  EXPECT_TRUE(std::isnan(plot::fitPowerLaw({10}, {1}).exponent));
  EXPECT_TRUE(std::isnan(plot::fitPowerLaw({10, 10}, {1, 2}).exponent));  // no spread in N
}

namespace {

// Every pair of boxes, and every box against the area/column rule of placeLabels.
void expectNoOverlap(const std::vector<plot::Placed>& p, const plot::Box& area, double columnX) {
  for (size_t i = 0; i < p.size(); ++i) {
    if (p[i].inColumn) {
      EXPECT_GE(p[i].box.x, columnX);
    } else {
      EXPECT_GE(p[i].box.x, area.x);
      EXPECT_GE(p[i].box.y, area.y);
      EXPECT_LE(p[i].box.x + p[i].box.w, area.x + area.w);
      EXPECT_LE(p[i].box.y + p[i].box.h, area.y + area.h);
    }
    for (size_t j = i + 1; j < p.size(); ++j)
      EXPECT_FALSE(plot::overlaps(p[i].box, p[j].box)) << i << " and " << j;
  }
}

}  // namespace

TEST(LabelPlacement, OverlapsMeansSharedArea) {
  EXPECT_TRUE(plot::overlaps({0, 0, 10, 10}, {5, 5, 10, 10}));
  EXPECT_TRUE(plot::overlaps({0, 0, 10, 10}, {2, 2, 1, 1}));      // inside
  EXPECT_FALSE(plot::overlaps({0, 0, 10, 10}, {10, 0, 10, 10}));  // touching edges
  EXPECT_FALSE(plot::overlaps({0, 0, 10, 10}, {0, 11, 10, 10}));
}

TEST(LabelPlacement, NoTwoLabelsOverlapEvenOnOnePoint) {
  const plot::Box area{70, 20, 500, 330};
  // Thirty labels on one point: the free places around it fill, the rest go to the column.
  std::vector<double> x(30, 300), y(30, 200), w;
  for (int i = 0; i < 30; ++i) w.push_back(plot::labelWidth(std::string(5 + i % 12, 'm')));
  const auto p = plot::placeLabels(x, y, w, area, 4, 584, 20);
  ASSERT_EQ(p.size(), 30u);
  expectNoOverlap(p, area, 584);
  int column = 0;
  for (const plot::Placed& q : p) column += q.inColumn ? 1 : 0;
  EXPECT_GT(column, 0);
  EXPECT_LT(column, 30);
  for (size_t i = 0; i < p.size(); ++i) EXPECT_EQ(p[i].box.w, w[i]);
}

TEST(LabelPlacement, NoTwoLabelsOverlapOnRandomClusters) {
  const plot::Box area{70, 20, 500, 330};
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    std::uniform_real_distribution<double> cx(70, 570), cy(20, 350), d(-15, 15);
    const double ox = cx(rng), oy = cy(rng);
    std::vector<double> x, y, w;
    for (int i = 0; i < 25; ++i) {
      x.push_back(std::clamp(ox + d(rng), 70.0, 570.0));
      y.push_back(std::clamp(oy + d(rng), 20.0, 350.0));
      w.push_back(plot::labelWidth(std::string(3 + (i * 7) % 15, 'x')));
    }
    expectNoOverlap(plot::placeLabels(x, y, w, area, 4, 584, 20), area, 584);
  }
}

TEST(LabelPlacement, AnIsolatedPointKeepsItsLabelBesideIt) {
  const plot::Box area{0, 0, 400, 300};
  const auto p = plot::placeLabels({100}, {100}, {40}, area, 4, 410, 0);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_FALSE(p[0].inColumn);
  EXPECT_EQ(p[0].box.x, 100 + 4 + 2);  // the first place: right of the point, centred on it
  EXPECT_EQ(p[0].box.y, 100 - plot::kLabelH / 2);
}

TEST(LogLogSvg, LegendStatesTheFittedExponentAndR2) {
  plot::Series a{"thesis", {100, 1000, 10000}, {1, 10, 100}};
  plot::Series b{"embree", {100, 1000, 10000}, {0.5, 0.5 * std::pow(10, 0.5), 5}};
  plot::Series c{"none", {100}, {0}};  // nothing a log can show
  const std::string svg = plot::svgLogLog("frame time", "spheres N", "ms", {a, b, c});
  EXPECT_NE(svg.find("thesis: ~ N^1.00, R\u00b2 1.0000 (3 points)"), std::string::npos) << svg;
  EXPECT_NE(svg.find("embree: ~ N^0.50, R\u00b2 1.0000 (3 points)"), std::string::npos) << svg;
  EXPECT_NE(svg.find("none: no fit (0 points)"), std::string::npos) << svg;
  size_t circles = 0;
  for (size_t at = svg.find("class='pt'"); at != std::string::npos;
       at = svg.find("class='pt'", at + 1))
    ++circles;
  EXPECT_EQ(circles, 6u);
  // Decade ticks 0.1 ... 100 on y, 100 ... 10000 on x.
  for (const char* t : {">0.1<", ">1<", ">10<", ">100<", ">1000<", ">10000<"})
    EXPECT_NE(svg.find(t), std::string::npos) << t;
}
