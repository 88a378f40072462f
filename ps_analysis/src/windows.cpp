#include "syncseg/ps_analysis/windows.hpp"

#include <algorithm>
#include <array>
#include <Eigen/QR>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

#include "syncseg/core/constants.hpp"
#include "syncseg/ps_analysis/orbit_solver.hpp"

namespace syncseg::ps {
namespace {

using core::QuietPolicy;

// The family parameter is searched away from its ends (T1 -> 0 or T: Γ -> infinity).
constexpr double kParameterEdge = 1e-9;
// Refinement depth for cells whose Γ moves too much between samples.
constexpr int kMaxRefineDepth = 40;
// At g = 0 the asymmetric branches of the T1 family meet the symmetric line at T1 = T/2 in
// the pitchfork; the T1 family is not evaluated closer than this (in periods), so that its
// pieces end there, apart from the symmetric line's. Γ there exceeds the pitchfork's by
// ~6.5·this² relative (6.5e-16: rounding). (It was 1e-6 while M(T1) was used there: its
// rounding noise, ~1e-16/this, was the larger error; the offset form has none.)
constexpr double kSymmetricExclusion = 1e-8;
// A point this close (relative) to a turning point of Γ is a fold rather than a pitchfork:
// the test compares Γ on both sides at this offset of the parameter.
constexpr double kTurningProbe = 1e-7;
// Where a cell is split instead of its midpoint when the midpoint is a singular point.
constexpr double kOffCentreSplit = 0.375;
// The rounding of Γ and of the indicators near an end is estimated from this many samples on
// each side (evaluation_error); its scatter is scaled by kNoiseSafety, because a few samples'
// largest deviation falls short of the noise's range (measured: the factor 2 bounds the true
// error in every one of the precise reference's cases, tests/ps_analysis/window_reference_test.cpp).
constexpr int kNoiseSamples = 4;
constexpr double kRoundingFloor = 4.0;
constexpr double kNoiseSafety = 2.0;
// At g > 0 the pole of Γ(T1) at T1 = T/2 is always sampled, with geometric samples
// T/2 ± T·2^-k towards it, k in [first, last]: from about the grid's spacing down to the
// resolution of the parameter (ulp(1/2) = 2^-53). The fold at the window's low end sits at
// δ/T ≈ 1.3(1-ε)g/(ω²H) from the pole (1e-11 at f = 1e6 with ε = 0.5, 2e-8 at ε = 0.999999,
// f = 50), far inside one uniform cell, whose end samples both read Γ beyond the range: the
// region was never refined and a piece could be joined across the pole.
constexpr int kPoleRefineFirst = 8;
constexpr int kPoleRefineLast = 53;

enum Indicator : int { kLow, kHigh, kApproachBottom, kApproachTop, kClearance, kMarginPlus, kMarginMinus, kSolver, kCount };

BoundaryKind kind_of(int indicator) {
  switch (indicator) {
    case kLow:
    case kHigh: return BoundaryKind::RangeEnd;
    case kApproachBottom:
    case kApproachTop: return BoundaryKind::GrazingImpact;
    case kClearance:
    case kSolver: return BoundaryKind::Grazing;
    case kMarginPlus: return BoundaryKind::Fold;  // refined to Pitchfork by the turning test
    case kMarginMinus: return BoundaryKind::PeriodDoubling;
    default: return BoundaryKind::None;
  }
}

// A one-parameter curve of candidate period-1 orbits.
struct Curve {
  std::function<std::optional<Orbit>(double)> orbit_at;
  double lo = 0.0, hi = 0.0;  // parameter range
  double tolerance = 0.0;     // parameter bracket width
  bool symmetric_line = false;
  BoundaryKind irregular_kind = BoundaryKind::RangeEnd;  // what an irregular neighbour means
  std::vector<double> must_sample;  // parameters always sampled (known singular points)
  // At g > 0: the orbit at T1 = T/2 + d·T, d resolved below ulp(1/2) (the parameter x is
  // T1/T and the pole sits at x = 1/2). Ends near the pole are root-found in ln|d|.
  std::function<std::optional<Orbit>(double)> orbit_at_offset;
};

struct Sample {
  double p = 0.0;
  bool regular = false;
  Orbit orbit;
  Multipliers multipliers;
  std::array<double, kCount> ind{};
  bool good() const {
    return regular && std::all_of(ind.begin(), ind.end(), [](double x) { return x > 0.0; });
  }
};

class Scanner {
 public:
  Scanner(const OrbitParams& params, const WindowOptions& options, int& evaluations)
      : params_(params), options_(options), evals_(evaluations) {}

  Sample sample(const Curve& curve, double p) const {
    ++evals_;
    Sample s;
    s.p = p;
    const auto o = curve.orbit_at(p);
    if (!o || !std::isfinite(o->gamma)) return s;
    s.regular = true;
    s.orbit = *o;
    const double eps4 = std::pow(params_.restitution, 4);
    const double v_scale = std::max(o->gamma * params_.omega(), 1e-300);
    const double z_scale = params_.room + o->gamma;
    s.ind[kLow] = o->gamma - options_.gamma_low;
    s.ind[kHigh] = options_.gamma_high - o->gamma;
    if (o->gamma > 2.0 * options_.gamma_high) {
      // Far out of range: skip the expensive checks, keep signs that say "out".
      s.ind.fill(1.0);
      s.ind[kHigh] = options_.gamma_high - o->gamma;
      return s;
    }
    const Admissibility a = check_admissibility(params_, *o);
    s.ind[kApproachBottom] = a.approach_bottom / v_scale;
    s.ind[kApproachTop] = a.approach_top / v_scale;
    s.ind[kClearance] = std::isfinite(a.clearance) ? a.clearance / z_scale : 1.0;
    s.ind[kSolver] = a.solver_agrees ? 1.0 : -1.0;
    s.multipliers = multipliers(orbit_jacobian(params_, *o));
    s.ind[kMarginPlus] = 1.0 + eps4 - s.multipliers.trace;
    s.ind[kMarginMinus] = 1.0 + eps4 + s.multipliers.trace;
    return s;
  }

  // Samples over the curve, refined where Γ jumps.
  std::vector<Sample> scan(const Curve& curve) const {
    std::vector<Sample> out;
    const int n = options_.grid;
    std::vector<double> grid;
    for (int i = 0; i < n; ++i) grid.push_back(curve.lo + (curve.hi - curve.lo) * double(i) / double(n - 1));
    grid.insert(grid.end(), curve.must_sample.begin(), curve.must_sample.end());
    std::sort(grid.begin(), grid.end());
    Sample prev = sample(curve, grid.front());
    out.push_back(prev);
    for (std::size_t i = 1; i < grid.size(); ++i) {
      const double p = grid[i];
      Sample next = sample(curve, p);
      refine(curve, prev, next, out, 0);
      out.push_back(next);
      prev = next;
    }
    return out;
  }

  // The boundary between a good sample `in` and a bad sample `out`.
  WindowEnd boundary(const Curve& curve, const Sample& in, const Sample& out) const {
    const double din = in.p - 0.5, dout = out.p - 0.5;  // exact
    if (curve.orbit_at_offset && din * dout > 0.0 && std::max(std::abs(din), std::abs(dout)) < kPoleZone) {
      // Near the pole: the same search on the curve u -> T1 = T/2 ± T e^u (relative
      // resolution in δ, tolerance 1e-15 in u; lo/hi set the turning probe to 1e-7 in u).
      const double sign = din > 0.0 ? 1.0 : -1.0;
      Curve log_curve;
      log_curve.orbit_at = [&curve, sign](double u) { return curve.orbit_at_offset(sign * std::exp(u)); };
      log_curve.lo = 0.0;
      log_curve.hi = 1.0;
      log_curve.tolerance = curve.tolerance;
      log_curve.irregular_kind = curve.irregular_kind;
      const Sample in_u = sample(log_curve, std::log(std::abs(din)));
      const Sample out_u = sample(log_curve, std::log(std::abs(dout)));
      if (in_u.good() && !out_u.good()) return boundary(log_curve, in_u, out_u);
    }
    int which = -1;
    double best = out.p;
    std::pair<double, double> bracket{in.p, out.p};
    for (int k = 0; k < kCount; ++k) {
      if (!(out.regular && out.ind[k] <= 0.0)) continue;
      auto f = [&](double p) {
        const Sample s = sample(curve, p);
        return s.regular ? s.ind[k] : -1.0;
      };
      std::pair<double, double> br;
      if (k == kSolver) {
        br = bisect_good(curve, in.p, out.p, k);
      } else {
        boost::uintmax_t iters = 200;
        const double tol = curve.tolerance;
        auto close = [tol](double a, double b) { return std::abs(b - a) <= tol; };
        const double fa = in.ind[k], fb = out.ind[k];
        if (fb == 0.0) {
          br = {out.p, out.p};
        } else {
          // TOMS748 wants a < b; the good end may lie on either side.
          br = in.p < out.p
                   ? boost::math::tools::toms748_solve(f, in.p, out.p, fa, fb, close, iters, QuietPolicy())
                   : boost::math::tools::toms748_solve(f, out.p, in.p, fb, fa, close, iters, QuietPolicy());
        }
      }
      const double root = 0.5 * (br.first + br.second);
      if (which < 0 || std::abs(root - in.p) < std::abs(best - in.p)) {
        which = k;
        best = root;
        bracket = br;
      }
    }
    if (which < 0) {  // `out` is irregular: bisect on regularity and goodness
      bracket = bisect_good(curve, in.p, out.p, -1);
      best = 0.5 * (bracket.first + bracket.second);
    }
    WindowEnd end;
    const Sample at = sample(curve, best);
    const Sample a = sample(curve, bracket.first), b = sample(curve, bracket.second);
    // The bracket's midpoint can be irregular when the end is a singular point: then its
    // regular end, not the scan's last good sample (a grid cell away).
    const Sample& use = at.regular ? at : a.regular ? a : b.regular ? b : in;
    end.gamma = use.orbit.gamma;
    end.orbit = use.orbit;
    end.multipliers = use.multipliers;
    if (a.regular && b.regular) {
      end.error = std::abs(b.orbit.gamma - a.orbit.gamma);
    } else {
      // One bracket end is irregular (the end is a singular point of the curve): the Γ change
      // over twice the bracket's width on the regular side, not the distance to the scan's
      // last good sample, which is a grid cell away (1e-7 relative at the g = 0 pitchfork).
      const Sample& good = a.regular ? a : b;
      const double width = bracket.second - bracket.first;
      const Sample back = sample(curve, good.p + (a.regular ? -2.0 : 2.0) * width);
      end.error = good.regular && back.regular ? std::abs(good.orbit.gamma - back.orbit.gamma)
                                               : std::abs(end.gamma - in.orbit.gamma);
    }
    // Never below the rounding of Γ itself (at a fold Γ is flat across the bracket), which M
    // amplifies by ~1/(1 − ε) over the whole family (ps_analysis/README.md §1): a
    // systematic error, the same at neighbouring parameters, so not in evaluation_error's
    // scatter. Measured against the precise reference at ε in (0.95, 0.999): up to
    // 2.1 ε_mach Γ/(1 − ε); the factor 4 leaves margin.
    end.error = std::max(end.error, kRoundingFloor * std::numeric_limits<double>::epsilon() * end.gamma /
                                        (1.0 - params_.restitution));
    // The bracket's width does not see the rounding of Γ(p) and of the indicator, which the
    // precise reference measured at up to ~5e-15 relative (M(T1) loses digits towards the
    // pole): add it.
    if (at.regular && which != kLow && which != kHigh) end.error += evaluation_error(curve, at, which);
    end.kind = which < 0 ? curve.irregular_kind : kind_of(which);
    if (end.kind == BoundaryKind::Fold) {
      const double h = kTurningProbe * (curve.hi - curve.lo);
      const Sample left = sample(curve, best - h), right = sample(curve, best + h);
      if (left.regular && right.regular) {
        const bool turning = (left.orbit.gamma - end.gamma) * (right.orbit.gamma - end.gamma) > 0.0;
        if (!turning) end.kind = BoundaryKind::Pitchfork;
      }
    }
    return end;
  }

 private:
  // The rounding error of an end at `at` that the bracket does not see: the scatter of Γ
  // about a quadratic over 2·kNoiseSamples + 1 neighbouring parameters a few ulps apart (Γ's own
  // rounding), and the scatter of the indicator that defines the end, turned into Γ
  // through the slopes of both (the root's position moves by noise/slope). Safety factor
  // kNoiseSafety: the largest scatter of a few samples underestimates the noise's range.
  double evaluation_error(const Curve& curve, const Sample& at, int which) const {
    const double h = std::max(curve.tolerance, 4.0 * (std::nextafter(std::abs(at.p), INFINITY) - std::abs(at.p)));
    std::vector<double> j_of, gamma_of, ind_of;
    for (int j = -kNoiseSamples; j <= kNoiseSamples; ++j) {
      const Sample s = j == 0 ? at : sample(curve, at.p + j * h);
      if (!s.regular) continue;
      j_of.push_back(j);
      gamma_of.push_back(s.orbit.gamma - at.orbit.gamma);
      ind_of.push_back(which >= 0 ? s.ind[which] : 0.0);
    }
    if (j_of.size() < 5) return 0.0;
    const double gamma_noise = quadratic_scatter(j_of, gamma_of);
    double position_noise = 0.0;
    if (which >= 0 && which != kSolver) {
      const double H = kTurningProbe * (curve.hi - curve.lo);
      const Sample left = sample(curve, at.p - H), right = sample(curve, at.p + H);
      if (left.regular && right.regular) {
        const double ind_slope = std::abs(right.ind[which] - left.ind[which]);
        const double gamma_slope = std::abs(right.orbit.gamma - left.orbit.gamma);
        if (ind_slope > 0.0) position_noise = gamma_slope * quadratic_scatter(j_of, ind_of) / ind_slope;
      }
    }
    return kNoiseSafety * (gamma_noise + position_noise);
  }

  // The largest deviation of y from its least-squares quadratic in x.
  static double quadratic_scatter(const std::vector<double>& x, const std::vector<double>& y) {
    Eigen::MatrixXd A(x.size(), 3);
    Eigen::VectorXd b(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      A.row(Eigen::Index(i)) << 1.0, x[i], x[i] * x[i];
      b(Eigen::Index(i)) = y[i];
    }
    const Eigen::VectorXd c = A.colPivHouseholderQr().solve(b);
    return (A * c - b).cwiseAbs().maxCoeff();
  }

  void refine(const Curve& curve, const Sample& a, const Sample& b, std::vector<Sample>& out, int depth) const {
    if (depth >= kMaxRefineDepth || !a.regular || !b.regular) return;
    const double g_top = options_.gamma_high;
    if (std::min(a.orbit.gamma, b.orbit.gamma) > g_top) return;
    // The step is relative to the cell's own Γ, not to the range's top: relative to
    // gamma_high = 100 a cell could span Γ 0.0815..0.0835 and hide a period-doubling gap
    // there between two stable samples, so the window depended on the searched range.
    const double g_cell = std::max(std::min(a.orbit.gamma, b.orbit.gamma), options_.gamma_low);
    const bool jump = std::abs(a.orbit.gamma - b.orbit.gamma) > options_.max_gamma_step * g_cell;
    // Two sign changes of one indicator hidden in a cell show as a mismatch of goodness
    // only sometimes; a Γ jump is the reliable refinement signal.
    if (!jump) return;
    // A cell one ulp wide (next to the pole's samples at T/2 ± T·2^-53) cannot be split:
    // recursing on it would cost 2^depth samples.
    const double m = 0.5 * (a.p + b.p);
    if (!(m > std::min(a.p, b.p) && m < std::max(a.p, b.p))) return;
    Sample mid = sample(curve, m);
    if (!mid.regular) {
      // The midpoint hit a singular point of the family (at g > 0 the pole of Γ(T1) at
      // T1 = T/2, exactly the midpoint of two grid points symmetric about it). Stopping
      // here would leave the whole cell unrefined (a fold near the pole was then found
      // only by bisecting on goodness and reported as a range end); split off-centre.
      const Sample alt = sample(curve, a.p + kOffCentreSplit * (b.p - a.p));
      if (alt.regular) mid = alt;
    }
    refine(curve, a, mid, out, depth + 1);
    out.push_back(mid);
    refine(curve, mid, b, out, depth + 1);
  }

  // Bisection on "indicator k > 0" (k < 0: on goodness) between a good and a bad point.
  std::pair<double, double> bisect_good(const Curve& curve, double good, double bad, int k) const {
    for (int i = 0; i < 200 && std::abs(bad - good) > curve.tolerance; ++i) {
      const double mid = 0.5 * (good + bad);
      const Sample s = sample(curve, mid);
      const bool ok = k < 0 ? s.good() : (s.regular && s.ind[k] > 0.0);
      (ok ? good : bad) = mid;
    }
    return {std::min(good, bad), std::max(good, bad)};
  }

  const OrbitParams& params_;
  const WindowOptions& options_;
  int& evals_;
};

void collect_pieces(const Scanner& scanner, const Curve& curve, std::vector<StablePiece>& pieces) {
  const std::vector<Sample> s = scanner.scan(curve);
  std::size_t i = 0;
  while (i < s.size()) {
    if (!s[i].good()) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < s.size() && s[j + 1].good()) ++j;
    WindowEnd a, b;
    if (i == 0) {
      a.gamma = s[i].orbit.gamma;
      a.kind = BoundaryKind::RangeEnd;
      a.orbit = s[i].orbit;
      a.multipliers = s[i].multipliers;
    } else {
      a = scanner.boundary(curve, s[i], s[i - 1]);
    }
    if (j + 1 == s.size()) {
      b.gamma = s[j].orbit.gamma;
      b.kind = BoundaryKind::RangeEnd;
      b.orbit = s[j].orbit;
      b.multipliers = s[j].multipliers;
    } else {
      b = scanner.boundary(curve, s[j], s[j + 1]);
    }
    StablePiece piece;
    piece.symmetric_line = curve.symmetric_line;
    if (a.gamma <= b.gamma) {
      piece.low = a;
      piece.high = b;
    } else {
      piece.low = b;
      piece.high = a;
    }
    // Γ is monotone inside a stable piece unless λ touches +1 without crossing; never
    // report a range narrower than the samples show.
    for (std::size_t k = i; k <= j; ++k) {
      const double gk = s[k].orbit.gamma;
      if (gk < piece.low.gamma || gk > piece.high.gamma) {
        WindowEnd& e = gk < piece.low.gamma ? piece.low : piece.high;
        e.gamma = gk;
        e.error = std::abs(gk - (k > i ? s[k - 1].orbit.gamma : gk));
        e.kind = BoundaryKind::None;
        e.orbit = s[k].orbit;
        e.multipliers = s[k].multipliers;
      }
    }
    pieces.push_back(piece);
    i = j + 1;
  }
}

}  // namespace

void WindowOptions::validate() const {
  core::require_positive("window.gamma_low", gamma_low);
  core::require_positive("window.gamma_high", gamma_high);
  if (!(gamma_high > gamma_low))
    throw core::ParameterError("window.gamma_high", gamma_high, "> window.gamma_low");
  if (grid < 64) throw core::ParameterError("window.grid", grid, ">= 64");
  // The refinement's samples grow as 1 / max_gamma_step (about 10 per branch each, the log of
  // the Γ range): 1e-5 takes about 8 s a window at the paper's parameters; 1e-9 (the old
  // lower end) had no result after 120 s and would take about a day.
  constexpr double kMinGammaStep = 1e-5;
  if (!(max_gamma_step >= kMinGammaStep && max_gamma_step <= 0.5))
    throw core::ParameterError("window.max_gamma_step", max_gamma_step,
                               "[1e-05, 0.5] (the refinement's work grows as 1/max_gamma_step: 1e-5 takes "
                               "about 8 s a window)");
  core::require_in_closed("window.parameter_tolerance", parameter_tolerance, 1e-17, 1e-6);
}

std::string WindowEnd::describe() const {
  std::ostringstream out;
  out.precision(12);
  out << "Gamma = " << gamma << " (+-" << error << "), " << to_string(kind);
  return out.str();
}

std::vector<GammaInterval> WindowReport::other_stable() const {
  std::vector<GammaInterval> other;
  for (const auto& piece : pieces)
    if (!piece.primary) other.push_back({piece.low, piece.high});
  return other;
}

std::string WindowReport::report() const {
  std::ostringstream out;
  out.precision(12);
  out << "eps = " << params.restitution << ", H = " << params.room << ", f = " << params.frequency
      << ", g = " << params.gravity << "\n";
  if (!stable) {
    out << "  no PS window in the searched range\n";
  } else {
    out << "  stable:          " << stable->low.gamma << " < Gamma < " << stable->high.gamma << "\n"
        << "    low end:  " << stable->low.describe() << "\n    high end: " << stable->high.describe() << "\n";
    for (const auto& u : unique) {
      out << "  unique period-1: " << u.low.gamma << " < Gamma < " << u.high.gamma << "\n"
          << "    low end:  " << u.low.describe() << "\n    high end: " << u.high.describe() << "\n";
    }
  }
  out << "  stable pieces: " << pieces.size() << "; largest boundary error " << max_error << "; "
      << orbit_evaluations << " orbit evaluations\n";
  return out.str();
}

WindowReport find_windows(const OrbitParams& params, const WindowOptions& options) {
  params.validate();
  options.validate();
  WindowReport report;
  report.params = params;
  const OrbitFamily family(params);
  const Scanner scanner(params, options, report.orbit_evaluations);
  const double T = params.period();

  Curve by_ascent;
  by_ascent.lo = kParameterEdge;
  by_ascent.hi = 1.0 - kParameterEdge;
  by_ascent.tolerance = options.parameter_tolerance;
  by_ascent.orbit_at = [&](double x) -> std::optional<Orbit> {
    if (params.gravity == 0.0 && std::abs(x - 0.5) < kSymmetricExclusion) return std::nullopt;
    // M at x·T; near the pole the offset form at δ = (x - 1/2)T exactly, not x·T - T/2.
    const auto p = family.at(x * T, (x - 0.5) * T);
    if (!p.regular) return std::nullopt;
    return complete_orbit(params, p.gamma, p.phi1, x * T);
  };
  if (params.gravity > 0.0)
    by_ascent.orbit_at_offset = [&](double d) -> std::optional<Orbit> {
      const auto p = family.at_offset(d * T);
      if (!p.regular) return std::nullopt;
      return complete_orbit(params, p.gamma, p.phi1, 0.5 * T + d * T);
    };
  // At g = 0 the only irregular point in range is T1 = T/2, the pitchfork.
  if (params.gravity == 0.0) {
    by_ascent.irregular_kind = BoundaryKind::Pitchfork;
    by_ascent.must_sample = {0.5};
  } else {
    // The pole itself (irregular: no piece spans it) and its neighbourhood on every scale.
    by_ascent.must_sample = {0.5};
    for (int k = kPoleRefineFirst; k <= kPoleRefineLast; ++k) {
      by_ascent.must_sample.push_back(0.5 - std::ldexp(1.0, -k));
      by_ascent.must_sample.push_back(0.5 + std::ldexp(1.0, -k));
    }
  }
  collect_pieces(scanner, by_ascent, report.pieces);

  if (params.gravity == 0.0) {
    // The symmetric line T1 = T/2: y = y0 + s n, Γ = sqrt(|y0|² + s²).
    Eigen::Matrix2d M;
    Eigen::Vector2d c;
    family.system(0.5 * T, M, c);
    const Eigen::Vector2d m = M.row(0).transpose();
    const Eigen::Vector2d y0 = (c(0) / m.squaredNorm()) * m;
    const Eigen::Vector2d along(-m(1) / m.norm(), m(0) / m.norm());
    const double reach2 = options.gamma_high * options.gamma_high * 4.0 - y0.squaredNorm();
    if (reach2 > 0.0) {
      const double reach = std::sqrt(reach2);
      Curve line;
      line.lo = -reach;
      line.hi = reach;
      line.tolerance = options.parameter_tolerance * options.gamma_high;
      line.symmetric_line = true;
      line.orbit_at = [&, y0, along](double s) -> std::optional<Orbit> {
        const Eigen::Vector2d y = y0 + s * along;
        return complete_orbit(params, y.norm(), std::atan2(y(1), y(0)), 0.5 * T);
      };
      collect_pieces(scanner, line, report.pieces);
    }
  }

  std::sort(report.pieces.begin(), report.pieces.end(),
            [](const StablePiece& a, const StablePiece& b) { return a.low.gamma < b.low.gamma; });
  for (const auto& p : report.pieces) report.max_error = std::max({report.max_error, p.low.error, p.high.error});
  if (report.pieces.empty()) return report;

  StablePiece& primary = report.pieces.front();
  primary.primary = true;
  report.stable = GammaInterval{primary.low, primary.high};

  // Level 2: remove every Γ where another stable piece exists.
  std::vector<GammaInterval> unique{*report.stable};
  for (std::size_t k = 1; k < report.pieces.size(); ++k) {
    const StablePiece& other = report.pieces[k];
    std::vector<GammaInterval> next;
    for (const auto& u : unique) {
      if (other.high.gamma <= u.low.gamma || other.low.gamma >= u.high.gamma) {
        next.push_back(u);
        continue;
      }
      // The end is where the second stable orbit appears or disappears: a fold on another
      // branch is named so; any other mechanism (at g = 0 the primary's own pitchfork, where
      // the asymmetric pair is born; a grazing or a period doubling of the other orbit)
      // keeps its own kind. (Every such end was called a fold, and the precise reference,
      // solving a fold there, found none: regression_unique_end_kind_test.)
      auto by_other = [](BoundaryKind k) { return k == BoundaryKind::Fold ? BoundaryKind::OtherBranchFold : k; };
      if (other.low.gamma > u.low.gamma) {
        GammaInterval left{u.low, other.low};
        left.high.kind = by_other(other.low.kind);
        left.high.other_orbit = true;
        next.push_back(left);
      }
      if (other.high.gamma < u.high.gamma) {
        GammaInterval right{other.high, u.high};
        right.low.kind = by_other(other.high.kind);
        right.low.other_orbit = true;
        next.push_back(right);
      }
    }
    unique = std::move(next);
  }
  report.unique = std::move(unique);
  return report;
}

}  // namespace syncseg::ps
