#pragma once
// Shared 1-D numerics: bisection on a predicate, scan-then-bisect for the first change of a
// predicate on a grid, golden-section search; and the k-subsets of n rotors (binomial,
// next_combination) that the failure-set and vertex enumerations walk. Header-only templates (no std::function, no
// allocation, no exceptions of their own), so the planner's noexcept real-time code uses them too.
//
// The NLP-based 1-D max-min (Ipopt / NLopt) is ftmr::optim::maximise_min (optim/maxmin_1d.hpp);
// the routines here are the derivative-free building blocks around it.

#include <cmath>
#include <cstddef>
#include <vector>

namespace ftmr::numerics {

/// C(n, k) as a double (0 outside 0 <= k <= n): the count of k-subsets, for work limits.
inline double binomial(int n, int k) noexcept {
  if (k < 0 || k > n) return 0;
  double r = 1;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

/// Advances `idx` (k sorted indices in [0, n)) to the next k-combination in lexicographic
/// order; false after the last (idx is then unchanged).
inline bool next_combination(std::vector<int>& idx, int n) noexcept {
  const int k = static_cast<int>(idx.size());
  int i = k - 1;
  while (i >= 0 && idx[static_cast<size_t>(i)] == n - k + i) --i;
  if (i < 0) return false;
  ++idx[static_cast<size_t>(i)];
  for (int j = i + 1; j < k; ++j) idx[static_cast<size_t>(j)] = idx[static_cast<size_t>(j - 1)] + 1;
  return true;
}

/// A bracket of a change of a boolean predicate: pred(keep) == the value it had at the start of the
/// bisection, pred(flip) is the other value; |flip - keep| <= the requested tolerance (or the
/// iteration cap was reached).
struct Bracket {
  double keep = 0;  ///< the end on the side of the starting value
  double flip = 0;  ///< the end on the other side
};

/// Bisection of [keep, flip] where pred(keep) == keep_value and pred(flip) != keep_value:
/// halves the bracket while |flip - keep| > tol, at most max_halvings times. pred is called only
/// at midpoints. keep may be above or below flip.
template <class Pred>
constexpr Bracket bisect(Pred&& pred, double keep, double flip, bool keep_value, double tol,
                         int max_halvings = 200) noexcept(noexcept(pred(keep))) {
  for (int it = 0; it < max_halvings && std::abs(flip - keep) > tol; ++it) {
    const double mid = 0.5 * (keep + flip);
    if (static_cast<bool>(pred(mid)) == keep_value) keep = mid;
    else flip = mid;
  }
  return {keep, flip};
}

/// Result of scan_then_bisect.
struct FirstChange {
  bool found = false;  ///< pred changed value somewhere on the grid
  int index = -1;      ///< grid index of the first point where it changed (found only)
  Bracket bracket;     ///< keep: last point with the starting value; flip: first with the other
};

/// Scans x_k = grid(k), k = 1..n-1 (grid monotone), for the first k with pred(x_k) != start_value,
/// where start_value is the (known) value of pred at x_0, then bisects [x_{k-1}, x_k] to tol.
/// When pred never changes, found = false and bracket.keep = bracket.flip = x_{n-1}.
/// pred is not called at x_0.
template <class Grid, class Pred>
constexpr FirstChange scan_then_bisect(Grid&& grid, int n, Pred&& pred, bool start_value,
                                       double tol) noexcept(noexcept(pred(grid(0)))) {
  FirstChange out;
  if (n <= 0) return out;
  double prev = grid(0);
  for (int k = 1; k < n; ++k) {
    const double x = grid(k);
    if (static_cast<bool>(pred(x)) != start_value) {
      out.found = true;
      out.index = k;
      out.bracket = bisect(pred, prev, x, start_value, tol);
      return out;
    }
    prev = x;
  }
  out.bracket = {prev, prev};
  return out;
}

/// Result of golden_section_max.
struct GoldenResult {
  double x = 0;      ///< the better of the two interior points at the end
  double value = 0;  ///< f(x)
};

/// Golden-section search for a maximum of f on [a, b] (f unimodal there), until b - a <= tol or
/// max_iter steps. One evaluation of f per step. f must return a double; map "undefined" to a
/// very low value in f itself.
template <class F>
constexpr GoldenResult golden_section_max(F&& f, double a, double b, double tol,
                                          int max_iter = 200) noexcept(noexcept(f(a))) {
  const double g = 0.6180339887498948482;  // (sqrt(5) - 1) / 2
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(c), fd = f(d);
  for (int it = 0; it < max_iter && (b - a) > tol; ++it) {
    if (fc > fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - g * (b - a);
      fc = f(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + g * (b - a);
      fd = f(d);
    }
  }
  return fc > fd ? GoldenResult{c, fc} : GoldenResult{d, fd};
}

}  // namespace ftmr::numerics
