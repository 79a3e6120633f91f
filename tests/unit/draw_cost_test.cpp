// The drawing domain's geometry and costs against the reference's figures (§1.2, §1.4, §2.4).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mops/draw/geometry.hpp"
#include "mops/task.hpp"

namespace mops::draw {
namespace {

// The paper's normalised performance with the drawing tasks' maximum error (kWrongCount).
TEST(NormalisedPerformance, FollowsThePaperAndClamps) {
  EXPECT_DOUBLE_EQ(NormalisedPerformance(0, kWrongCount), 1.0);
  EXPECT_DOUBLE_EQ(NormalisedPerformance(kWrongCount, kWrongCount), 0.0);
  EXPECT_NEAR(NormalisedPerformance(1.0, kWrongCount), 1 - std::log(2.0) / std::log1p(kWrongCount), 1e-15);
  EXPECT_DOUBLE_EQ(NormalisedPerformance(kInfeasible, kWrongCount), 0.0);  // clamped
  EXPECT_TRUE(std::isnan(NormalisedPerformance(1.0, std::nan(""))));
  EXPECT_TRUE(std::isnan(NormalisedPerformance(std::nan(""), kWrongCount)));
}

struct Line {
  double x0, y0, x1, y1;
};

// Strokes the camera sees of commanded board-coordinate lines (the reference's commanded mode).
std::vector<Stroke> Commanded(const std::vector<Line>& lines) {
  const Board board;
  const CameraModel camera = TopCamera();
  std::vector<Stroke> strokes;
  for (const Line& l : lines) {
    const Eigen::Vector2d a = camera.Project(board.SurfacePoint(l.x0, l.y0));
    const Eigen::Vector2d b = camera.Project(board.SurfacePoint(l.x1, l.y1));
    strokes.push_back(Stroke{a, b - a});
  }
  return strokes;
}

double Term(const CostReport& r, const std::string& name) {
  for (const auto& [n, v] : r.terms) {
    if (n == name) return v;
  }
  return std::nan("");
}

// The recorded Star.txt program at its initial guess: centre (0.32, 0.24), outer radius 0.2.
std::vector<Line> StarLines() {
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 5; ++i) {
    const double outer = i * 2 * std::numbers::pi / 5 - std::numbers::pi / 2;
    points.emplace_back(0.32 + 0.2 * std::cos(outer), 0.24 + 0.2 * std::sin(outer));
    const double inner = outer + std::numbers::pi / 5;
    points.emplace_back(0.32 + 0.1 * std::cos(inner), 0.24 + 0.1 * std::sin(inner));
  }
  std::vector<Line> lines;
  for (int i = 0; i < 10; ++i) {
    lines.push_back({points[i].x(), points[i].y(), points[(i + 1) % 10].x(), points[(i + 1) % 10].y()});
  }
  return lines;
}

TEST(DrawGeometry, BoardCornersProjectWhereTheReferenceSays) {
  const Board board;
  const CameraModel camera = TopCamera();
  const Eigen::Vector3d corner = board.SurfacePoint(0, 0, 0.001);
  EXPECT_NEAR(corner.x(), -0.32, 1e-4);
  EXPECT_NEAR(corner.y(), 0.2139, 1e-4);
  EXPECT_NEAR(corner.z(), 0.8059, 1e-4);
  const struct {
    double x, y, u, v;
  } expected[] = {{0, 0, 171.46, 289.60}, {0.64, 0, 468.54, 289.60}, {0, 0.48, 52.60, 70.03},
                  {0.64, 0.48, 587.40, 70.03}, {0.32, 0.24, 320.00, 211.18}};
  for (const auto& e : expected) {
    const Eigen::Vector2d px = camera.Project(board.SurfacePoint(e.x, e.y));
    EXPECT_NEAR(px.x(), e.u, 0.01) << e.x << ", " << e.y;
    EXPECT_NEAR(px.y(), e.v, 0.01) << e.x << ", " << e.y;
  }
  EXPECT_TRUE(board.Inside(0.1, 0.1));
  EXPECT_FALSE(board.Inside(0.0, 0.1));  // strict, as the reference
  const Eigen::Vector2d back = board.BoardCoordinates(board.SurfacePoint(0.2, 0.3));
  EXPECT_NEAR(back.x(), 0.2, 1e-12);
  EXPECT_NEAR(back.y(), 0.3, 1e-12);
}

TEST(DrawCosts, StarInitialGuessIs41_58) {
  const CostReport r = StarCost(Commanded(StarLines()));
  EXPECT_NEAR(r.total, 41.58, 0.01);
  EXPECT_NEAR(Term(r, "connectivity"), 0.0, 1e-9);
  EXPECT_NEAR(Term(r, "outer_radius"), 11.48, 0.01);
  EXPECT_NEAR(Term(r, "inner_radius"), 8.93, 0.01);
  EXPECT_NEAR(Term(r, "angular_spacing"), 21.17, 0.01);
  EXPECT_EQ(Term(r, "size"), 0.0);
}

TEST(DrawCosts, PentagonInitialGuessIs72_00) {
  std::vector<Line> lines;
  for (int k = 0; k < 5; ++k) {
    const double a = k * 2 * std::numbers::pi / 5, b = (k + 1) * 2 * std::numbers::pi / 5;
    lines.push_back({0.32 + 0.1 * std::cos(a), 0.24 + 0.1 * std::sin(a), 0.32 + 0.1 * std::cos(b), 0.24 + 0.1 * std::sin(b)});
  }
  const CostReport r = PentagonCost(Commanded(lines));
  EXPECT_NEAR(r.total, 72.00, 0.01);
  EXPECT_NEAR(Term(r, "side_length"), 9.38, 0.01);
  EXPECT_NEAR(Term(r, "radius"), 4.76, 0.01);
  EXPECT_NEAR(Term(r, "interior_angle"), 30.15, 0.01);
  EXPECT_NEAR(Term(r, "angular_spacing"), 27.72, 0.01);
}

TEST(DrawCosts, EarlyExitsAndSizePenalty) {
  std::vector<Stroke> nine(9);
  EXPECT_EQ(StarCost(nine).total, kWrongCount);
  std::vector<Stroke> ten = Commanded(StarLines());
  ten[3].start.x() = std::nan("");
  EXPECT_EQ(StarCost(ten).total, kInfeasible);
  // A star a tenth the size pays the size penalty.
  std::vector<Line> small = StarLines();
  for (Line& l : small) l = {0.32 + (l.x0 - 0.32) / 10, 0.24 + (l.y0 - 0.24) / 10, 0.32 + (l.x1 - 0.32) / 10, 0.24 + (l.y1 - 0.24) / 10};
  EXPECT_EQ(Term(StarCost(Commanded(small)), "size"), kSizePenalty);
}

TEST(DrawCosts, HashParallelismWrapsModuloPi) {
  // A perfect # in pixels, with both horizontal lines drawn right to left at ±179°.
  const double s = 120;
  auto stroke = [](double x, double y, double dx, double dy) { return Stroke{{x, y}, {dx, dy}}; };
  const double tilt = s * std::tan(1.0 * std::numbers::pi / 180);
  std::vector<Stroke> hash = {stroke(280, 140, 0, s), stroke(320, 140, 0, s), stroke(340, 160 - tilt / 2, -s, tilt / 2),
                              stroke(340, 200 + tilt / 2, -s, -tilt / 2)};
  const CostReport fixed = HashCost(hash, false);
  const CostReport compat = HashCost(hash, true);
  EXPECT_LT(Term(fixed, "parallelism"), 0.1);
  EXPECT_GT(Term(compat, "parallelism"), 400.0);  // the reference's ~480 (§2.3)
  std::vector<Stroke> three_vertical = hash;
  three_vertical[2].vector = {0, s};
  EXPECT_EQ(HashCost(three_vertical).total, kInfeasible);
}

}  // namespace
}  // namespace mops::draw

namespace mops::draw {
namespace {

TEST(DrawCosts, AHandMadeHashCostsWhatItsTermsSay) {
  // Verticals at u = 300 and 340, horizontals at v = 180 and 220, all 120 px long: spacing 40/120.
  const std::vector<Stroke> hash = {{{300, 140}, {0, 120}}, {{340, 140}, {0, 120}}, {{260, 180}, {120, 0}},
                                    {{260, 220}, {120, 0}}};
  const CostReport r = HashCost(hash);
  auto term = [&](const std::string& name) {
    for (const auto& [n, v] : r.terms) {
      if (n == name) return v;
    }
    return std::nan("");
  };
  EXPECT_NEAR(term("straightness"), 0.0, 1e-12);
  EXPECT_NEAR(term("parallelism"), 0.0, 1e-12);
  EXPECT_NEAR(term("perpendicularity"), 0.0, 1e-12);
  // d_h = d_v = 40 / (120 + 1e-6): 300 * 2 * (1/3 - 0.33)^2 = 0.00667
  EXPECT_NEAR(term("spacing"), 300.0 * 2 * std::pow(40.0 / (120 + 1e-6) - 0.33, 2), 1e-9);
  EXPECT_NEAR(term("spacing"), 0.00667, 1e-5);
  // Every crossing is at a third of both lines.
  EXPECT_NEAR(term("intersection"), 0.0, 1e-9);
  EXPECT_NEAR(term("length_consistency"), 0.0, 1e-12);
  EXPECT_NEAR(term("length_balance"), 0.0, 1e-12);
  EXPECT_EQ(term("size"), 0.0);
  EXPECT_NEAR(r.total, 0.00667, 1e-5);
}

}  // namespace
}  // namespace mops::draw
