#include "mops/push/costs.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>

#include "mops/error.hpp"

namespace mops::push {

CostReport CircleCost(const std::vector<Eigen::Vector2d>& p, double radius) {
  if (p.size() < 2) throw Error("the circle cost needs at least two blocks, got " + std::to_string(p.size()));
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& x : p) c += x;
  c /= static_cast<double>(p.size());
  double rad = 0, neigh = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    rad += std::pow(radius - (p[i] - c).norm(), 2);
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (j != i) nearest = std::min(nearest, (p[j] - p[i]).norm());
    }
    neigh += std::pow(radius - nearest, 2);
  }
  CostReport r;
  r.total = 1000 * rad + neigh;
  r.terms = {{"radius", 1000 * rad}, {"neighbours", neigh}};
  return r;
}

CostReport LineCost(const std::vector<Eigen::Vector2d>& p, LineFit fit) {
  if (p.size() < 3) throw Error("the line cost needs at least three blocks, got " + std::to_string(p.size()));
  const double n = static_cast<double>(p.size());
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& x : p) c += x;
  c /= n;
  Eigen::Vector2d origin = c, direction;
  std::vector<double> residual;
  if (fit == LineFit::kOls) {  // y = m x + b, vertical residuals
    double sxx = 0, sxy = 0, syy = 0;
    for (const auto& x : p) {
      sxx += (x.x() - c.x()) * (x.x() - c.x());
      sxy += (x.x() - c.x()) * (x.y() - c.y());
      syy += (x.y() - c.y()) * (x.y() - c.y());
    }
    if (sxx <= 1e-12 * syy || sxx == 0) throw Error("the line cost (reference fit y = m x + b) is undefined for blocks on a vertical line");
    const double m = sxy / sxx, b = c.y() - m * c.x();
    for (const auto& x : p) residual.push_back(x.y() - (m * x.x() + b));
    origin = {0, b};
    direction = Eigen::Vector2d(1, m).normalized();
  } else {  // the principal direction of the points
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (const auto& x : p) cov += (x - c) * (x - c).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
    direction = eig.eigenvectors().col(1);
    const Eigen::Vector2d normal(-direction.y(), direction.x());
    for (const auto& x : p) residual.push_back(normal.dot(x - c));
  }
  double fit_cost = 0;
  for (double r : residual) fit_cost += r * r;
  fit_cost /= n;
  std::vector<double> t;
  for (const auto& x : p) t.push_back(direction.dot(x - origin));
  std::sort(t.begin(), t.end());
  std::vector<double> gaps;
  for (std::size_t k = 1; k < t.size(); ++k) gaps.push_back(t[k] - t[k - 1]);
  double mean = 0;
  for (double g : gaps) mean += g;
  mean /= static_cast<double>(gaps.size());
  double space = 0;
  for (double g : gaps) space += (g - mean) * (g - mean);
  space /= static_cast<double>(gaps.size());
  CostReport r;
  r.total = 1e4 * fit_cost + 1e2 * space;
  r.terms = {{"fit", 1e4 * fit_cost}, {"spacing", 1e2 * space}};
  return r;
}

CostReport WallCost(const WallState& s, bool reference_compat) {
  const double pos = std::pow(4 * (s.block - s.target).norm(), 2);
  const double wall = -std::log(std::max((s.wall.head<2>() - s.block.head<2>()).norm(), 1e-12));
  const double init = -std::log(std::max((s.block - s.initial).norm(), 0.001));
  const double endeff = reference_compat ? (s.block - 4 * s.gripper).squaredNorm() : std::pow(4 * (s.block - s.gripper).norm(), 2);
  const double endeff_wall = -(s.wall - s.gripper).norm();
  CostReport r;
  r.terms = {{"position", 2.0 * pos}, {"wall", 0.01 * wall}, {"initial", 0.01 * init}, {"gripper", 0.7 * endeff},
             {"gripper_wall", 0.2 * endeff_wall}};
  for (const auto& [name, v] : r.terms) r.total += v;
  return r;
}

}  // namespace mops::push
