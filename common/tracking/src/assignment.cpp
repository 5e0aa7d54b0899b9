#include "dsaa/tracking/assignment.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

namespace dsaa::tracking {

std::vector<int> solve_assignment(const std::vector<double>& cost, std::size_t rows, std::size_t cols,
                                  double forbidden) {
  std::vector<int> result(rows, -1);
  if (rows == 0 || cols == 0) return result;
  // Work on an n x m matrix with n <= m (transpose if needed). Forbidden entries get a penalty
  // larger than any sum of allowed costs, so the count of real pairs is maximised first.
  const bool transpose = rows > cols;
  const std::size_t n = transpose ? cols : rows, m = transpose ? rows : cols;
  double max_allowed = 0;
  for (double c : cost)
    if (c < forbidden) max_allowed = std::max(max_allowed, std::abs(c));
  const double penalty = (2.0 * max_allowed + 1.0) * double(n + 1);
  auto a = [&](std::size_t i, std::size_t j) {  // 1-based i in [1, n], j in [1, m]
    const double c = transpose ? cost[(j - 1) * cols + (i - 1)] : cost[(i - 1) * cols + (j - 1)];
    return c >= forbidden ? penalty : c;
  };
  // Hungarian algorithm with potentials (Kuhn-Munkres, O(n^2 m)).
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0), v(m + 1, 0);
  std::vector<std::size_t> p(m + 1, 0), way(m + 1, 0);
  for (std::size_t i = 1; i <= n; ++i) {
    p[0] = i;
    std::size_t j0 = 0;
    std::vector<double> minv(m + 1, inf);
    std::vector<char> used(m + 1, 0);
    do {
      used[j0] = 1;
      const std::size_t i0 = p[j0];
      double delta = inf;
      std::size_t j1 = 0;
      for (std::size_t j = 1; j <= m; ++j)
        if (!used[j]) {
          const double cur = a(i0, j) - u[i0] - v[j];
          if (cur < minv[j]) { minv[j] = cur; way[j] = j0; }
          if (minv[j] < delta) { delta = minv[j]; j1 = j; }
        }
      for (std::size_t j = 0; j <= m; ++j)
        if (used[j]) { u[p[j]] += delta; v[j] -= delta; }
        else minv[j] -= delta;
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const std::size_t j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0);
  }
  for (std::size_t j = 1; j <= m; ++j) {
    if (p[j] == 0) continue;
    const std::size_t i = p[j];
    const std::size_t r = transpose ? j - 1 : i - 1, c = transpose ? i - 1 : j - 1;
    if (cost[r * cols + c] < forbidden) result[r] = int(c);
  }
  return result;
}

namespace {
struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(std::size_t(n)) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[std::size_t(x)] != x) x = parent[std::size_t(x)] = parent[std::size_t(parent[std::size_t(x)])];
    return x;
  }
  void unite(int a, int b) { parent[std::size_t(find(a))] = find(b); }
};
}  // namespace

std::vector<int> associate_gnn(const std::vector<GatedPair>& pairs, int n_tracks, int n_plots) {
  std::vector<int> result(std::size_t(n_tracks), -1);
  if (pairs.empty()) return result;
  // Nodes: tracks 0..T-1, plots T..T+P-1.
  UnionFind uf(n_tracks + n_plots);
  for (const auto& g : pairs) uf.unite(g.track, n_tracks + g.plot);
  // Group pairs by cluster root.
  std::vector<int> order(pairs.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<int> root(pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) root[k] = uf.find(pairs[k].track);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return root[std::size_t(a)] < root[std::size_t(b)]; });
  constexpr double kForbidden = std::numeric_limits<double>::max();
  std::vector<int> tracks, plots;
  std::vector<double> cost;
  for (std::size_t s = 0; s < order.size();) {
    std::size_t e = s;
    while (e < order.size() && root[std::size_t(order[e])] == root[std::size_t(order[s])]) ++e;
    tracks.clear();
    plots.clear();
    for (std::size_t k = s; k < e; ++k) {
      tracks.push_back(pairs[std::size_t(order[k])].track);
      plots.push_back(pairs[std::size_t(order[k])].plot);
    }
    std::sort(tracks.begin(), tracks.end());
    tracks.erase(std::unique(tracks.begin(), tracks.end()), tracks.end());
    std::sort(plots.begin(), plots.end());
    plots.erase(std::unique(plots.begin(), plots.end()), plots.end());
    if (tracks.size() == 1 && plots.size() == 1) {
      result[std::size_t(tracks[0])] = plots[0];
    } else {
      cost.assign(tracks.size() * plots.size(), kForbidden);
      for (std::size_t k = s; k < e; ++k) {
        const auto& g = pairs[std::size_t(order[k])];
        const std::size_t r = std::size_t(std::lower_bound(tracks.begin(), tracks.end(), g.track) - tracks.begin());
        const std::size_t c = std::size_t(std::lower_bound(plots.begin(), plots.end(), g.plot) - plots.begin());
        cost[r * plots.size() + c] = std::min(cost[r * plots.size() + c], g.cost);
      }
      const std::vector<int> a = solve_assignment(cost, tracks.size(), plots.size(), kForbidden);
      for (std::size_t r = 0; r < tracks.size(); ++r)
        if (a[r] >= 0) result[std::size_t(tracks[r])] = plots[std::size_t(a[r])];
    }
    s = e;
  }
  return result;
}

}  // namespace dsaa::tracking
