#include "mops/draw/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mops::draw {
namespace {

using V2 = Eigen::Vector2d;
constexpr double kPi = std::numbers::pi;

// Unsigned angle between two vectors from the clipped normalised dot product; NaN when either is
// shorter than 1e-6 (the reference skips such pairs).
double Angle(const V2& a, const V2& b) {
  const double na = a.norm(), nb = b.norm();
  if (na < 1e-6 || nb < 1e-6) return std::nan("");
  return std::acos(std::clamp(a.dot(b) / (na * nb), -1.0, 1.0));
}

double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

double Variance(const std::vector<double>& v) {  // population variance, as numpy
  const double m = Mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

// The early exits common to every task: wrong count, then any NaN.
bool EarlyExit(const std::vector<Stroke>& strokes, std::size_t count, CostReport* report) {
  if (strokes.size() != count) {
    report->total = kWrongCount;
    report->note = "expected " + std::to_string(count) + " lines, got " + std::to_string(strokes.size());
    return true;
  }
  for (const Stroke& s : strokes) {
    if (!s.start.allFinite() || !s.vector.allFinite()) {
      report->total = kInfeasible;
      report->note = "a line is infeasible or outside the board";
      return true;
    }
  }
  return false;
}

void Add(CostReport* r, const std::string& name, double value) {
  r->terms.emplace_back(name, value);
  r->total += value;
}

V2 Centre(const std::vector<Stroke>& strokes) {
  V2 c = V2::Zero();
  for (const Stroke& s : strokes) c += s.start;
  return c / static_cast<double>(strokes.size());
}

double MeanLength(const std::vector<Stroke>& strokes) {
  double s = 0;
  for (const Stroke& st : strokes) s += st.vector.norm();
  return s / static_cast<double>(strokes.size());
}

// Sum over consecutive start-point pairs around the centre of (angle - expected)^2.
double AngularSpacing(const std::vector<Stroke>& strokes, const V2& c, double expected) {
  double sum = 0;
  const std::size_t n = strokes.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double a = Angle(strokes[i].start - c, strokes[(i + 1) % n].start - c);
    if (!std::isnan(a)) sum += (a - expected) * (a - expected);
  }
  return sum;
}

}  // namespace

Eigen::Vector3d Board::SurfacePoint(double x, double y, double above) const {
  return pose * Eigen::Vector3d(x - width / 2, y - height / 2, thickness / 2 + above);
}

Eigen::Vector2d Board::BoardCoordinates(const Eigen::Vector3d& world) const {
  const Eigen::Vector3d local = pose.Inverse() * world;
  return {local.x() + width / 2, local.y() + height / 2};
}

CameraModel TopCamera() {
  CameraModel c;
  c.name = "top";
  c.pose.p = {0.0, 0.45, 1.5};
  c.pose.R << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  c.fx = c.fy = 322.2;
  c.cx = 320;
  c.cy = 180;
  c.width = 640;
  c.height = 360;
  return c;
}

CostReport StarCost(const std::vector<Stroke>& strokes) {
  CostReport r;
  if (EarlyExit(strokes, 10, &r)) return r;
  double connectivity = 0;
  for (std::size_t i = 0; i < 10; ++i) {
    connectivity += (strokes[i].start + strokes[i].vector - strokes[(i + 1) % 10].start).squaredNorm();
  }
  const V2 c = Centre(strokes);
  std::vector<double> outer, inner;
  for (std::size_t i = 0; i < 10; ++i) ((i % 2 == 0) ? outer : inner).push_back((strokes[i].start - c).norm());
  auto consistency = [](const std::vector<double>& radii) {
    const double m = Mean(radii), v = Variance(radii);
    return m > 1e-3 ? 500.0 * v / (m * m + 1e-6) : 500.0 * v;
  };
  const double ratio = Mean(outer) / (Mean(inner) + 1e-6);
  const double ratio_term = ratio < 1.5 ? 300.0 * (1.5 - ratio) * (1.5 - ratio) : 100.0 * (ratio - 2.0) * (ratio - 2.0);
  Add(&r, "connectivity", 100.0 * connectivity);
  Add(&r, "outer_radius", consistency(outer) + ratio_term);
  Add(&r, "inner_radius", consistency(inner));
  Add(&r, "angular_spacing", 100.0 * AngularSpacing(strokes, c, kPi / 5));
  Add(&r, "size", MeanLength(strokes) + 1e-6 < 35.0 ? kSizePenalty : 0.0);
  return r;
}

CostReport PentagonCost(const std::vector<Stroke>& strokes) {
  CostReport r;
  if (EarlyExit(strokes, 5, &r)) return r;
  double connectivity = 0;
  std::vector<double> lengths, radii;
  const V2 c = Centre(strokes);
  for (std::size_t i = 0; i < 5; ++i) {
    connectivity += (strokes[i].start + strokes[i].vector - strokes[(i + 1) % 5].start).squaredNorm();
    lengths.push_back(strokes[i].vector.norm());
    radii.push_back((strokes[i].start - c).norm());
  }
  const double mean_length = Mean(lengths), mean_radius = Mean(radii);
  const double side = mean_length <= 1e-6 ? kInfeasible : 500.0 * Variance(lengths) / (mean_length * mean_length);
  const double radius = mean_radius <= 1e-6 ? kInfeasible : 300.0 * Variance(radii) / (mean_radius * mean_radius);
  double interior = 0;
  for (std::size_t i = 0; i < 5; ++i) {
    const double a = Angle(-strokes[(i + 4) % 5].vector, strokes[i].vector);
    if (!std::isnan(a)) interior += 100.0 * (a - 3 * kPi / 5) * (a - 3 * kPi / 5);
  }
  Add(&r, "connectivity", 500.0 * connectivity);
  Add(&r, "side_length", side);
  Add(&r, "radius", radius);
  Add(&r, "interior_angle", interior);
  Add(&r, "angular_spacing", 100.0 * AngularSpacing(strokes, c, 2 * kPi / 5));
  Add(&r, "closure", 200.0 * (strokes[0].start - (strokes[4].start + strokes[4].vector)).squaredNorm());
  Add(&r, "size", mean_length + 1e-6 < 30.0 ? kSizePenalty : 0.0);
  return r;
}

CostReport HashCost(const std::vector<Stroke>& strokes, bool reference_compat) {
  CostReport r;
  if (EarlyExit(strokes, 4, &r)) return r;
  std::vector<std::size_t> h, v;
  for (std::size_t i = 0; i < 4; ++i) {
    (std::abs(strokes[i].vector.x()) > std::abs(strokes[i].vector.y()) ? h : v).push_back(i);
  }
  if (h.size() != 2 || v.size() != 2) {
    r.total = kInfeasible;
    r.note = "a hash needs 2 horizontal and 2 vertical lines, got " + std::to_string(h.size()) + " and " +
             std::to_string(v.size());
    return r;
  }
  const auto& S = strokes;
  double lengths = 0;
  for (const Stroke& s : S) lengths += s.vector.norm();
  const double mean_length = lengths / 4 + 1e-6;
  double straight = 0;
  for (std::size_t i : h) straight += 100.0 * std::pow(std::abs(S[i].vector.y()) / (S[i].vector.norm() + 1e-6), 2);
  for (std::size_t i : v) straight += 100.0 * std::pow(std::abs(S[i].vector.x()) / (S[i].vector.norm() + 1e-6), 2);
  auto delta = [&](std::size_t a, std::size_t b) {
    const double aa = std::atan2(S[a].vector.y(), S[a].vector.x()), ab = std::atan2(S[b].vector.y(), S[b].vector.x());
    const double d = std::abs(aa - ab);
    if (reference_compat) return std::min(d, kPi - d);  // negative when d > pi: the reference's bug
    const double m = std::fmod(d, kPi);
    return std::min(m, kPi - m);
  };
  const double dh = delta(h[0], h[1]), dv = delta(v[0], v[1]);
  double perpendicular = 0, intersection = 0;
  for (std::size_t i : h) {
    for (std::size_t j : v) {
      const double cosine = S[i].vector.dot(S[j].vector) / (S[i].vector.norm() * S[j].vector.norm() + 1e-6);
      perpendicular += 50.0 * cosine * cosine;
      // Segment-segment intersection parameters: s_i + ta v_i = s_j + tb v_j.
      const double denominator = S[i].vector.x() * S[j].vector.y() - S[i].vector.y() * S[j].vector.x();
      if (std::abs(denominator) < 1e-6) {
        intersection += 300.0;
        continue;
      }
      const V2 d = S[j].start - S[i].start;
      const double ta = (d.x() * S[j].vector.y() - d.y() * S[j].vector.x()) / denominator;
      const double tb = (d.x() * S[i].vector.y() - d.y() * S[i].vector.x()) / denominator;
      if (ta >= 0 && ta <= 1 && tb >= 0 && tb <= 1) {
        const double ea = std::min(std::abs(ta - 1.0 / 3), std::abs(ta - 2.0 / 3));
        const double eb = std::min(std::abs(tb - 1.0 / 3), std::abs(tb - 2.0 / 3));
        intersection += 150.0 * (ea * ea + eb * eb);
      } else {
        intersection += 300.0;
      }
    }
  }
  const double d_h = std::abs(S[h[0]].start.y() - S[h[1]].start.y()) / mean_length;
  const double d_v = std::abs(S[v[0]].start.x() - S[v[1]].start.x()) / mean_length;
  const double spacing = 300.0 * ((d_h - 0.33) * (d_h - 0.33) + (d_v - 0.33) * (d_v - 0.33)) + 100.0 * (d_h - d_v) * (d_h - d_v);
  const double lh0 = S[h[0]].vector.norm(), lh1 = S[h[1]].vector.norm();
  const double lv0 = S[v[0]].vector.norm(), lv1 = S[v[1]].vector.norm();
  const double consistency = 50.0 * std::pow((lh0 - lh1) / ((lh0 + lh1) / 2 + 1e-6), 2) +
                             50.0 * std::pow((lv0 - lv1) / ((lv0 + lv1) / 2 + 1e-6), 2);
  const double balance = 20.0 * std::pow((lh0 + lh1 - lv0 - lv1) / (lh0 + lh1 + lv0 + lv1 + 1e-6), 2);
  Add(&r, "straightness", straight);
  Add(&r, "parallelism", 50.0 * dh * dh + 50.0 * dv * dv);
  Add(&r, "perpendicularity", perpendicular);
  Add(&r, "spacing", spacing);
  Add(&r, "intersection", intersection);
  Add(&r, "length_consistency", consistency);
  Add(&r, "length_balance", balance);
  Add(&r, "size", mean_length < 75.0 ? kSizePenalty : 0.0);
  return r;
}

}  // namespace mops::draw
