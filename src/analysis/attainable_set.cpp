// Attainable torque set T(v): box-edge crossings -> CGAL convex_hull_3 -> merged facets.
// The math is stated in include/ftmr/analysis/attainable_set.hpp. This is the only translation
// unit of ftmr_analysis that includes the CGAL hull and LP headers for it.
#include "ftmr/analysis/attainable_set.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "ftmr/core/effectiveness.hpp"
#include "ftmr/core/validation.hpp"

namespace ftmr::analysis {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;

std::string fmt(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

void check_arguments(const TorqueMap& A, const RotorVec& a, const RotorVec& lo, const RotorVec& hi,
                     double v) {
  const Eigen::Index m = A.cols();
  if (m < 1) throw std::invalid_argument("attainable_torque_set: A: expected at least 1 column, got 0");
  if (a.size() != m || lo.size() != m || hi.size() != m)
    throw std::invalid_argument("attainable_torque_set: a, lo, hi: expected size " + std::to_string(m) +
                                " (columns of A), got " + std::to_string(a.size()) + ", " +
                                std::to_string(lo.size()) + ", " + std::to_string(hi.size()));
  if (!A.allFinite() || !a.allFinite() || !lo.allFinite() || !hi.allFinite())
    throw std::invalid_argument("attainable_torque_set: A, a, lo, hi: expected finite entries");
  for (Eigen::Index i = 0; i < m; ++i)
    if (!(lo[i] < hi[i]))
      throw std::invalid_argument("attainable_torque_set: box: expected lo < hi, got lo[" + std::to_string(i) +
                                  "] = " + fmt(lo[i]) + ", hi = " + fmt(hi[i]));
  if (!std::isfinite(v))
    throw std::invalid_argument("attainable_torque_set: required_thrust: expected a finite value");
}

/// Largest |column k of A| * (hi_k - lo_k): the torque scale for tolerances (N m).
double torque_scale(const TorqueMap& A, const RotorVec& lo, const RotorVec& hi) {
  double s = 0.0;
  for (Eigen::Index k = 0; k < A.cols(); ++k) s = std::max(s, A.col(k).norm() * (hi[k] - lo[k]));
  return s;
}

/// Crossings of {a u = v} with the edges of the box (see header). Images in torque space.
std::vector<Vec3> candidates(const TorqueMap& A, const RotorVec& a, const RotorVec& lo, const RotorVec& hi,
                             double v, double thrust_tol) {
  const int m = static_cast<int>(A.cols());
  std::vector<Vec3> pts;
  RotorVec u(m);
  const std::uint32_t combos = std::uint32_t{1} << (m - 1);
  for (int i = 0; i < m; ++i) {  // edge direction
    for (std::uint32_t bits = 0; bits < combos; ++bits) {
      double s = 0.0;
      for (int k = 0, b = 0; k < m; ++k) {
        if (k == i) continue;
        u[k] = (bits >> b++) & 1U ? hi[k] : lo[k];
        s += a[k] * u[k];
      }
      if (std::abs(a[i]) > 0.0) {
        const double ui = (v - s) / a[i];
        const double span_tol = thrust_tol / std::abs(a[i]);
        if (ui < lo[i] - span_tol || ui > hi[i] + span_tol) continue;
        u[i] = std::clamp(ui, lo[i], hi[i]);
        pts.push_back(A * u);
      } else if (std::abs(s - v) <= thrust_tol) {  // edge lies in the hyperplane
        u[i] = lo[i];
        pts.push_back(A * u);
        u[i] = hi[i];
        pts.push_back(A * u);
      }
    }
  }
  return pts;
}

/// Removes points within `tol` (max-norm) of an earlier one (sort by x, sweep a window).
void dedupe(std::vector<Vec3>* pts, double tol) {
  std::sort(pts->begin(), pts->end(), [](const Vec3& p, const Vec3& q) { return p.x() < q.x(); });
  std::vector<Vec3> out;
  out.reserve(pts->size());
  size_t window_start = 0;
  for (const Vec3& p : *pts) {
    while (window_start < out.size() && out[window_start].x() < p.x() - tol) ++window_start;
    bool dup = false;
    for (size_t j = window_start; j < out.size() && !dup; ++j) dup = (out[j] - p).cwiseAbs().maxCoeff() <= tol;
    if (!dup) out.push_back(p);
  }
  *pts = std::move(out);
}

Vec3 to_vec(const Point& p) { return Vec3(p.x(), p.y(), p.z()); }

struct Plane {
  Vec3 n;
  double b;
};

void check_direction(const Vec3& d) {
  if (!d.allFinite() || !(d.norm() > 0.0))
    throw std::invalid_argument("attainable_torque_set: d: expected a finite non-zero direction");
}

}  // namespace

bool AttainableSetOptions::IsValid(std::string* why) const {
  if (!std::isfinite(required_thrust))
    return InvalidBecause(why, "required_thrust: expected a finite value (negative = m g), got " + fmt(required_thrust));
  if (!(boundary_tolerance > 0.0 && boundary_tolerance <= 1e-3))
    return InvalidBecause(why, "boundary_tolerance: expected a value in (0, 1e-3], got " + fmt(boundary_tolerance));
  return true;
}

const char* to_string(AttainableStatus s) {
  switch (s) {
    case AttainableStatus::kOk: return "ok";
    case AttainableStatus::kHoverOnBoundary: return "hover_on_boundary";
    case AttainableStatus::kHoverNotAttainable: return "hover_not_attainable";
    case AttainableStatus::kThrustNotAttainable: return "thrust_not_attainable";
    case AttainableStatus::kDegenerate: return "degenerate";
  }
  return "unknown";
}

AttainableSetReport attainable_torque_set(const TorqueMap& A, const RotorVec& a, const RotorVec& lo,
                                          const RotorVec& hi, double v, const AttainableSetOptions& options) {
  ValidateOrThrow(options, "AttainableSetOptions");
  check_arguments(A, a, lo, hi, v);
  const int m = static_cast<int>(A.cols());
  if (m > kMaxRotors)
    throw std::invalid_argument("attainable_torque_set: A: expected at most " + std::to_string(kMaxRotors) +
                                " columns, got " + std::to_string(m));

  AttainableSetReport rep;
  rep.required_thrust = v;
  const double rel = options.boundary_tolerance;

  // Range of the z-force over the box: v must lie in [vmin, vmax].
  double vmin = 0.0, vmax = 0.0, fscale = 0.0;
  for (int k = 0; k < m; ++k) {
    vmin += std::min(a[k] * lo[k], a[k] * hi[k]);
    vmax += std::max(a[k] * lo[k], a[k] * hi[k]);
    fscale += std::abs(a[k]) * (hi[k] - lo[k]);
  }
  const double thrust_tol = rel * std::max(fscale, 1e-300);
  if (v < vmin - thrust_tol || v > vmax + thrust_tol) {
    rep.status = AttainableStatus::kThrustNotAttainable;
    rep.message = "required thrust " + fmt(v) + " N outside the attainable range [" + fmt(vmin) + ", " +
                  fmt(vmax) + "] N";
    return rep;
  }

  const double tscale = torque_scale(A, lo, hi);
  const double ttol = rel * std::max(tscale, 1e-300);
  std::vector<Vec3> pts = candidates(A, a, lo, hi, v, thrust_tol);
  rep.num_candidates = static_cast<int>(pts.size());
  dedupe(&pts, 1e-3 * ttol);

  // Full-dimensional? Singular values of the centred cloud.
  if (pts.size() >= 4) {
    Vec3 c = Vec3::Zero();
    for (const Vec3& p : pts) c += p;
    c /= static_cast<double>(pts.size());
    Eigen::MatrixXd X(static_cast<Eigen::Index>(pts.size()), 3);
    for (size_t i = 0; i < pts.size(); ++i) X.row(static_cast<Eigen::Index>(i)) = (pts[i] - c).transpose();
    const Vec3 sv = Eigen::JacobiSVD<Eigen::MatrixXd>(X).singularValues();
    if (!(sv[2] > 1e3 * ttol)) pts.clear();
  } else {
    pts.clear();
  }
  if (pts.empty()) {
    rep.status = AttainableStatus::kDegenerate;
    rep.message = "torque set at thrust " + fmt(v) + " N has no 3-D interior (rank-deficient torque map or thrust at "
                  "the end of its range)";
    return rep;
  }

  std::vector<Point> cg;
  cg.reserve(pts.size());
  for (const Vec3& p : pts) cg.emplace_back(p.x(), p.y(), p.z());
  Mesh mesh;
  CGAL::convex_hull_3(cg.begin(), cg.end(), mesh);
  if (mesh.number_of_faces() < 4) {
    rep.status = AttainableStatus::kDegenerate;
    rep.message = "convex hull is not a polytope (" + std::to_string(mesh.number_of_faces()) + " faces)";
    return rep;
  }

  // Triangles (outward: CGAL orients faces counter-clockwise seen from outside), largest first.
  struct Tri {
    Vec3 p[3];
    Vec3 n;
    double area2;
    Mesh::Face_index f;
  };
  std::vector<Tri> tris;
  tris.reserve(mesh.number_of_faces());
  // The hull's face order and each face's first vertex follow CGAL's internal containers, whose
  // order can depend on heap addresses (a long-lived process such as a Python session got other
  // orders than a fresh CLI). So each triangle starts at its lexicographically smallest vertex
  // (orientation kept) and ties of area are broken by the vertices: the planes below, hence the
  // radius, are then the same bits whatever that order.
  const auto lex_less = [](const Vec3& a, const Vec3& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  };
  for (Mesh::Face_index f : mesh.faces()) {
    Tri t;
    int k = 0;
    for (Mesh::Vertex_index vi : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      if (k < 3) t.p[k] = to_vec(mesh.point(vi));
      ++k;
    }
    const int first = lex_less(t.p[1], t.p[0]) ? (lex_less(t.p[2], t.p[1]) ? 2 : 1) : (lex_less(t.p[2], t.p[0]) ? 2 : 0);
    std::rotate(t.p, t.p + first, t.p + 3);
    const Vec3 cr = (t.p[1] - t.p[0]).cross(t.p[2] - t.p[0]);
    t.area2 = cr.norm();
    t.n = t.area2 > 0.0 ? Vec3(cr / t.area2) : Vec3::Zero();
    t.f = f;
    tris.push_back(t);
  }
  std::sort(tris.begin(), tris.end(), [&lex_less](const Tri& x, const Tri& y) {
    if (x.area2 != y.area2) return x.area2 > y.area2;
    for (int k = 0; k < 3; ++k)
      if (x.p[k] != y.p[k]) return lex_less(x.p[k], y.p[k]);
    return false;
  });

  // Merge coplanar triangles: a triangle joins a plane if its normal agrees and its vertices lie
  // on the plane within the tolerance.
  std::vector<Plane> planes;
  std::vector<int> face_plane(mesh.number_of_faces(), -1);
  for (const Tri& t : tris) {
    int id = -1;
    for (size_t j = 0; j < planes.size() && id < 0; ++j) {
      const Plane& P = planes[j];
      bool on = t.area2 == 0.0 || t.n.dot(P.n) > 0.0;
      for (int k = 0; k < 3 && on; ++k) on = std::abs(P.n.dot(t.p[k]) - P.b) <= 10.0 * ttol;
      if (on) id = static_cast<int>(j);
    }
    if (id < 0) {
      if (t.area2 == 0.0) continue;  // zero-area sliver that fits no plane: no information
      planes.push_back({t.n, t.n.dot(t.p[0])});
      id = static_cast<int>(planes.size()) - 1;
    }
    face_plane[static_cast<size_t>(t.f.idx())] = id;
  }

  // Vertices of the polytope: hull vertices where planes with 3 independent normals meet.
  for (Mesh::Vertex_index vi : mesh.vertices()) {
    std::vector<int> ids;
    for (Mesh::Face_index f : CGAL::faces_around_target(mesh.halfedge(vi), mesh)) {
      if (f == Mesh::null_face()) continue;
      const int id = face_plane[static_cast<size_t>(f.idx())];
      if (id >= 0 && std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
    }
    bool corner = false;
    for (size_t i = 0; i < ids.size() && !corner; ++i)
      for (size_t j = i + 1; j < ids.size() && !corner; ++j)
        for (size_t k = j + 1; k < ids.size() && !corner; ++k) {
          const Vec3& n1 = planes[static_cast<size_t>(ids[i])].n;
          const Vec3& n2 = planes[static_cast<size_t>(ids[j])].n;
          const Vec3& n3 = planes[static_cast<size_t>(ids[k])].n;
          corner = std::abs(n1.dot(n2.cross(n3))) > 1e-6;
        }
    if (corner) rep.vertices.push_back(to_vec(mesh.point(vi)));
  }

  rep.facets.reserve(planes.size());
  rep.radius = planes.front().b;
  rep.closest_facet_normal = planes.front().n;
  for (const Plane& P : planes) {
    rep.facets.push_back({P.n, P.b});
    if (P.b < rep.radius) {
      rep.radius = P.b;
      rep.closest_facet_normal = P.n;
    }
  }
  if (rep.radius > ttol) {
    rep.status = AttainableStatus::kOk;
    rep.message = "hover torque is interior: ball radius " + fmt(rep.radius) + " N m";
  } else if (rep.radius >= -ttol) {
    rep.status = AttainableStatus::kHoverOnBoundary;
    rep.message = "zero torque lies on the boundary of the attainable torque set (no margin toward normal [" +
                  fmt(rep.closest_facet_normal.x()) + ", " + fmt(rep.closest_facet_normal.y()) + ", " +
                  fmt(rep.closest_facet_normal.z()) + "])";
    rep.radius = 0.0;  // within tolerance: no margin
  } else {
    rep.status = AttainableStatus::kHoverNotAttainable;
    rep.message = "zero torque is outside the attainable torque set at thrust " + fmt(v) + " N (signed margin " +
                  fmt(rep.radius) + " N m)";
  }
  for (int k = 0; k < 3; ++k) {
    const Vec3 e = Vec3::Unit(k);
    rep.max_torque_positive[k] = support(rep, e);
    rep.max_torque_negative[k] = support(rep, -e);
    rep.axis_reach_positive[k] = reach(rep, e);
    rep.axis_reach_negative[k] = reach(rep, -e);
  }
  return rep;
}

AttainableSetReport attainable_torque_set(const Airframe& airframe, RotorMask failed,
                                          const AttainableSetOptions& options) {
  std::string why;
  if (!IsValid(airframe, &why)) throw std::invalid_argument("attainable_torque_set: airframe: " + why);
  ValidateOrThrow(options, "AttainableSetOptions");
  const int n = airframe.num_rotors();
  if (failed & ~all_rotors(n))
    throw std::invalid_argument("attainable_torque_set: failed: expected rotor indices < " + std::to_string(n) +
                                ", got mask " + std::to_string(failed));
  const WrenchMap W = effectiveness(airframe, failed, FailedColumns::kRemoved);
  const int m = static_cast<int>(W.cols());
  RotorVec lo(m), hi(m);
  for (int i = 0, k = 0; i < n; ++i) {
    if (failed & rotor_bit(i)) continue;
    lo[k] = airframe.rotors[static_cast<size_t>(i)].command_min;
    hi[k] = airframe.rotors[static_cast<size_t>(i)].command_max;
    ++k;
  }
  const double v = options.required_thrust < 0.0 ? airframe.weight() : options.required_thrust;
  if (m == 0) {
    AttainableSetReport rep;
    rep.required_thrust = v;
    rep.status = AttainableStatus::kDegenerate;
    rep.message = "every rotor failed";
    return rep;
  }
  const TorqueMap A = torque_rows(W);
  const RotorVec a = W.row(5).transpose();
  return attainable_torque_set(A, a, lo, hi, v, options);
}

AttainableSetReport attainable_torque_set_nominal(const Airframe& airframe, const AttainableSetOptions& options) {
  return attainable_torque_set(airframe, RotorMask{0}, options);
}

std::vector<AttainableTiltSample> attainable_tilt_sweep(const Airframe& airframe, const std::vector<double>& thetas,
                                                        std::optional<int> failed_rotor,
                                                        const AttainableSetOptions& options) {
  const int n = airframe.num_rotors();
  if (failed_rotor && (*failed_rotor < 0 || *failed_rotor >= n))
    throw std::invalid_argument("attainable_tilt_sweep: failed_rotor: expected an index in [0, " + std::to_string(n) +
                                "), got " + std::to_string(*failed_rotor));
  std::vector<AttainableTiltSample> out;
  out.reserve(thetas.size());
  for (double theta : thetas) {
    if (!(theta > 0.0 && theta < 3.14159265358979323846))
      throw std::invalid_argument("attainable_tilt_sweep: thetas: expected values in (0, pi) rad, got " + fmt(theta));
    const Airframe af = with_uniform_tilt(airframe, theta);
    AttainableTiltSample s;
    s.theta = theta;
    const AttainableSetReport nom = attainable_torque_set(af, RotorMask{0}, options);
    s.nominal_status = nom.status;
    if (nom.status != AttainableStatus::kThrustNotAttainable && nom.status != AttainableStatus::kDegenerate)
      s.nominal_radius = nom.radius;
    bool have_all = true;
    for (int j = 0; j < n; ++j) {
      if (failed_rotor && *failed_rotor != j) continue;
      const AttainableSetReport r = attainable_torque_set(af, rotor_bit(j), options);
      const bool hull = r.status != AttainableStatus::kThrustNotAttainable && r.status != AttainableStatus::kDegenerate;
      if (!hull) {
        if (have_all) {
          have_all = false;
          s.status = r.status;
          s.worst_rotor = j;
          s.radius.reset();
        }
        continue;
      }
      if (have_all && (!s.radius || r.radius < *s.radius)) {
        s.radius = r.radius;
        s.status = r.status;
        s.worst_rotor = j;
      }
    }
    out.push_back(s);
  }
  return out;
}

double support(const AttainableSetReport& rep, const Vec3& d) {
  if (rep.vertices.empty()) return 0.0;
  double h = rep.vertices.front().dot(d);
  for (const Vec3& p : rep.vertices) h = std::max(h, p.dot(d));
  return h;
}

double reach(const AttainableSetReport& rep, const Vec3& d) {
  if (rep.status != AttainableStatus::kOk && rep.status != AttainableStatus::kHoverOnBoundary) return 0.0;
  if (!(d.norm() > 0.0) || rep.facets.empty()) return 0.0;
  double r = -1.0;
  for (const TorqueFacet& F : rep.facets) {
    const double nd = F.normal.dot(d);
    if (nd > 1e-12 * d.norm()) {
      const double t = std::max(F.offset, 0.0) / nd;
      r = r < 0.0 ? t : std::min(r, t);
    }
  }
  return std::max(r, 0.0);
}

namespace {

using ET = CGAL::Gmpzf;
using Program = CGAL::Quadratic_program<double>;
using Solution = CGAL::Quadratic_program_solution<ET>;

/// Reads the optimum and the first m variables (the commands u).
TorqueLpResult finish(const Solution& s, int m, bool maximise_negated_objective) {
  TorqueLpResult r;
  if (s.status() != CGAL::QP_OPTIMAL) return r;
  r.feasible = true;
  const double obj = CGAL::to_double(s.objective_value());
  r.value = maximise_negated_objective ? -obj : obj;
  r.u.resize(m);
  auto it = s.variable_values_begin();
  for (int i = 0; i < m; ++i, ++it) r.u[i] = CGAL::to_double(*it);
  return r;
}

}  // namespace

TorqueLpResult support_lp(const TorqueMap& A, const RotorVec& a, const RotorVec& lo, const RotorVec& hi, double v,
                          const Vec3& d) {
  check_arguments(A, a, lo, hi, v);
  check_direction(d);
  const int m = static_cast<int>(A.cols());
  Program lp(CGAL::EQUAL, false, 0, false, 0);
  const RotorVec c = A.transpose() * d;
  for (int i = 0; i < m; ++i) {
    lp.set_a(i, 0, a[i]);
    lp.set_l(i, true, lo[i]);
    lp.set_u(i, true, hi[i]);
    lp.set_c(i, -c[i]);  // CGAL minimises
  }
  lp.set_b(0, v);
  lp.set_r(0, CGAL::EQUAL);
  return finish(CGAL::solve_linear_program(lp, ET()), m, true);
}

TorqueLpResult reach_lp(const TorqueMap& A, const RotorVec& a, const RotorVec& lo, const RotorVec& hi, double v,
                        const Vec3& d) {
  check_arguments(A, a, lo, hi, v);
  check_direction(d);
  const int m = static_cast<int>(A.cols());
  const int t = m;  // variable index of t
  Program lp(CGAL::EQUAL, false, 0, false, 0);
  for (int i = 0; i < m; ++i) {
    for (int r = 0; r < 3; ++r) lp.set_a(i, r, A(r, i));
    lp.set_a(i, 3, a[i]);
    lp.set_l(i, true, lo[i]);
    lp.set_u(i, true, hi[i]);
  }
  for (int r = 0; r < 3; ++r) {
    lp.set_a(t, r, -d[r]);  // A u - t d = 0
    lp.set_b(r, 0.0);
  }
  lp.set_b(3, v);
  lp.set_l(t, false, 0.0);  // t free (see header)
  lp.set_u(t, false, 0.0);
  lp.set_c(t, -1.0);  // maximise t
  return finish(CGAL::solve_linear_program(lp, ET()), m, true);
}

}  // namespace ftmr::analysis
