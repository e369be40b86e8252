#include "reports/elo_fit.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <set>
#include <tuple>

#include <Eigen/Dense>

#include "reports/bootstrap.h"

namespace atlas {
namespace {

const double kScale = std::log(10.0) / 400.0;  // rating points to natural log-odds

// Win counts between the methods of a fit: A(i, j) = times i beat j, a draw one for each.
struct WinMatrix {
  std::vector<std::string> names;
  Eigen::MatrixXd A;
};

WinMatrix win_matrix(const std::vector<Game>& games, const std::map<std::string, double>& fixed) {
  std::set<std::string> all;
  for (const Game& g : games) all.insert({g.a, g.b});
  for (const auto& [name, elo] : fixed) all.insert(name);
  WinMatrix w{{all.begin(), all.end()}, Eigen::MatrixXd::Zero(Eigen::Index(all.size()), Eigen::Index(all.size()))};
  std::map<std::string, Eigen::Index> at;
  for (size_t i = 0; i < w.names.size(); ++i) at[w.names[i]] = Eigen::Index(i);
  for (const Game& g : games) {
    const Eigen::Index a = at[g.a], b = at[g.b];
    if (g.result > 0.25) w.A(a, b) += 1;
    if (g.result < 0.75) w.A(b, a) += 1;
  }
  return w;
}

// The groups of methods linked by games (connected components of A + A^T).
std::vector<std::vector<Eigen::Index>> groups(const Eigen::MatrixXd& A) {
  const Eigen::Index n = A.rows();
  std::vector<int> group(size_t(n), -1);
  std::vector<std::vector<Eigen::Index>> out;
  for (Eigen::Index s = 0; s < n; ++s) {
    if (group[size_t(s)] >= 0) continue;
    out.emplace_back();
    std::vector<Eigen::Index> stack{s};
    group[size_t(s)] = int(out.size() - 1);
    while (!stack.empty()) {
      const Eigen::Index i = stack.back();
      stack.pop_back();
      out.back().push_back(i);
      for (Eigen::Index j = 0; j < n; ++j)
        if (group[size_t(j)] < 0 && A(i, j) + A(j, i) > 0) {
          group[size_t(j)] = group[size_t(s)];
          stack.push_back(j);
        }
    }
    std::sort(out.back().begin(), out.back().end());
  }
  return out;
}

// Whether the likelihood of a group has a finite maximum: its win graph (i -> j when i beat j),
// with the fixed members merged into one node, is strongly connected.
bool has_maximum(const Eigen::MatrixXd& A, const std::vector<Eigen::Index>& members, const std::vector<bool>& fixed) {
  const size_t m = members.size();
  if (m < 2) return true;
  std::vector<size_t> node(m);
  size_t fixed_node = SIZE_MAX, nodes = 0;
  for (size_t k = 0; k < m; ++k) {
    if (fixed[size_t(members[k])]) {
      if (fixed_node == SIZE_MAX) fixed_node = nodes++;
      node[k] = fixed_node;
    } else {
      node[k] = nodes++;
    }
  }
  if (nodes < 2) return true;
  auto reaches_all = [&](bool forward) {
    std::vector<bool> seen(nodes, false);
    std::vector<size_t> stack{node[0]};
    seen[node[0]] = true;
    while (!stack.empty()) {
      const size_t u = stack.back();
      stack.pop_back();
      for (size_t a = 0; a < m; ++a) {
        if (node[a] != u) continue;
        for (size_t b = 0; b < m; ++b) {
          const double w = forward ? A(members[a], members[b]) : A(members[b], members[a]);
          if (w > 0 && !seen[node[b]]) {
            seen[node[b]] = true;
            stack.push_back(node[b]);
          }
        }
      }
    }
    return std::all_of(seen.begin(), seen.end(), [](bool s) { return s; });
  };
  return reaches_all(true) && reaches_all(false);
}

// The log-likelihood of natural-unit ratings x under win counts A, over the members of a group.
double log_likelihood(const Eigen::MatrixXd& A, const Eigen::VectorXd& x, const std::vector<Eigen::Index>& members) {
  double L = 0;
  for (Eigen::Index i : members)
    for (Eigen::Index j : members)
      if (A(i, j) > 0) L -= A(i, j) * std::log1p(std::exp(x(j) - x(i)));
  return L;
}

// Newton's method with a backtracking line search on the free members of one group (natural
// units); `free` are indices into x, the other members stay where they are.
void newton(const Eigen::MatrixXd& A, Eigen::VectorXd& x, const std::vector<Eigen::Index>& members,
            const std::vector<Eigen::Index>& free) {
  const Eigen::Index f = Eigen::Index(free.size());
  if (f == 0) return;
  double L = log_likelihood(A, x, members);
  for (int iteration = 0; iteration < 200; ++iteration) {
    Eigen::VectorXd g = Eigen::VectorXd::Zero(f);
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(f, f);
    std::map<Eigen::Index, Eigen::Index> slot;
    for (Eigen::Index k = 0; k < f; ++k) slot[free[size_t(k)]] = k;
    for (Eigen::Index k = 0; k < f; ++k) {
      const Eigen::Index i = free[size_t(k)];
      for (Eigen::Index j : members) {
        if (j == i) continue;
        const double n = A(i, j) + A(j, i);
        if (n == 0) continue;
        const double p = 1 / (1 + std::exp(x(j) - x(i)));
        g(k) += A(i, j) - n * p;
        H(k, k) -= n * p * (1 - p);
        if (const auto s = slot.find(j); s != slot.end()) H(k, s->second) += n * p * (1 - p);
      }
    }
    if (g.cwiseAbs().maxCoeff() < 1e-12) return;
    const Eigen::VectorXd step = H.ldlt().solve(-g);
    double t = 1;
    for (int halving = 0; halving < 40; ++halving, t /= 2) {
      Eigen::VectorXd y = x;
      for (Eigen::Index k = 0; k < f; ++k) y(free[size_t(k)]) += t * step(k);
      const double Ly = log_likelihood(A, y, members);
      if (Ly >= L - 1e-15 * std::abs(L)) {
        x = y;
        L = Ly;
        break;
      }
    }
    if (t * step.cwiseAbs().maxCoeff() < 1e-13) return;
  }
}

// The point fit of one win matrix: ratings in Elo points, and whether it had to be regularised.
struct PointFit {
  Eigen::VectorXd elo;
  std::vector<std::string> notes;
  bool regularised = false;
};

PointFit point_fit(const WinMatrix& w, const std::map<std::string, double>& fixed_elo) {
  const Eigen::Index n = Eigen::Index(w.names.size());
  Eigen::MatrixXd A = w.A;
  std::vector<bool> fixed(size_t(n), false);
  Eigen::VectorXd x = Eigen::VectorXd::Constant(n, 1000 * kScale);
  for (Eigen::Index i = 0; i < n; ++i)
    if (const auto it = fixed_elo.find(w.names[size_t(i)]); it != fixed_elo.end()) {
      fixed[size_t(i)] = true;
      x(i) = it->second * kScale;
    }
  PointFit out;
  for (const std::vector<Eigen::Index>& members : groups(A)) {
    std::vector<Eigen::Index> free;
    for (Eigen::Index i : members)
      if (!fixed[size_t(i)]) free.push_back(i);
    if (free.empty()) continue;
    if (members.size() == 1) {
      out.notes.push_back(w.names[size_t(members[0])] + " played no game: left at 1000");
      continue;
    }
    if (!has_maximum(A, members, fixed)) {
      std::string who;
      for (Eigen::Index i : members) {
        double won = 0, lost = 0;
        for (Eigen::Index j : members) won += A(i, j), lost += A(j, i);
        if (won == 0) who += (who.empty() ? "" : ", ") + w.names[size_t(i)] + " never won";
        if (lost == 0) who += (who.empty() ? "" : ", ") + w.names[size_t(i)] + " never lost";
      }
      if (who.empty()) who = "the methods split into groups that never beat one another";
      out.notes.push_back("regularised: " + who +
                          " (no finite maximum-likelihood rating); every pair that met got half a virtual draw");
      out.regularised = true;
      for (Eigen::Index i : members)
        for (Eigen::Index j : members)
          if (i != j && w.A(i, j) + w.A(j, i) > 0) A(i, j) += 0.5;
    }
    const bool anchored = free.size() < members.size();
    std::vector<Eigen::Index> solve = free;
    if (!anchored) solve.erase(solve.begin());  // gauge: the first one held while the rest move
    newton(A, x, members, solve);
    if (!anchored) {
      double mean = 0;
      for (Eigen::Index i : members) mean += x(i) / double(members.size());
      for (Eigen::Index i : members) x(i) += 1000 * kScale - mean;
    }
  }
  out.elo = x / kScale;
  for (Eigen::Index i = 0; i < n; ++i)
    if (fixed[size_t(i)]) out.elo(i) = fixed_elo.at(w.names[size_t(i)]);  // exactly as given
  return out;
}

// GPTEval3D's compute_glide_elo on the win counts A (utils/glide_elo.py): Adam on the loss
// sum A(i, j) log(1 + 10^((e_j - e_i) / 400)) from 1000, the fixed ratings' gradient zeroed.
Eigen::VectorXd glide_elo(const Eigen::MatrixXd& A, const std::vector<bool>& fixed, const Eigen::VectorXd& start) {
  const Eigen::Index n = A.rows();
  Eigen::VectorXd e = start, m = Eigen::VectorXd::Zero(n), v = Eigen::VectorXd::Zero(n);
  const double b1 = 0.9, b2 = 0.999, eps = 1e-8, lr = 0.1;
  double b1t = 1, b2t = 1;
  for (int t = 1; t <= 10000; ++t) {
    Eigen::VectorXd grad = Eigen::VectorXd::Zero(n);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j) {
        if (i == j || A(i, j) <= 0) continue;
        const double w = A(i, j) * kScale / (1.0 + std::exp(-kScale * (e(j) - e(i))));
        grad(j) += w;
        grad(i) -= w;
      }
    b1t *= b1;
    b2t *= b2;
    for (Eigen::Index q = 0; q < n; ++q) {
      const double g = fixed[size_t(q)] ? 0.0 : grad(q);
      m(q) = b1 * m(q) + (1 - b1) * g;
      v(q) = b2 * v(q) + (1 - b2) * g * g;
      e(q) -= lr * (m(q) / (1 - b1t)) / (std::sqrt(v(q) / (1 - b2t)) + eps);
    }
  }
  return e;
}

}  // namespace

EloFit fit_elo(const std::vector<Game>& games, const EloSettings& s) {
  const WinMatrix w = win_matrix(games, s.fixed);
  const PointFit p = point_fit(w, s.fixed);
  EloFit out;
  out.notes = p.notes;
  out.regularised = p.regularised;
  for (size_t i = 0; i < w.names.size(); ++i) {
    EloRating& r = out.ratings[w.names[i]];
    r.elo = r.low = r.high = p.elo(Eigen::Index(i));
    r.fixed = s.fixed.count(w.names[i]) > 0;
  }
  // GPTEval3D's gauge: each group without a fixed rating moved to where its Adam fit leaves it.
  std::map<std::string, double> shift;
  if (s.gpteval3d_gauge) {
    std::vector<bool> fixed(w.names.size());
    Eigen::VectorXd start = Eigen::VectorXd::Constant(Eigen::Index(w.names.size()), 1000);
    for (size_t i = 0; i < w.names.size(); ++i)
      if (const auto it = s.fixed.find(w.names[i]); it != s.fixed.end()) fixed[i] = true, start(Eigen::Index(i)) = it->second;
    const Eigen::VectorXd adam = glide_elo(w.A, fixed, start);
    for (const std::vector<Eigen::Index>& members : groups(w.A)) {
      bool anchored = false;
      double offset = 0;
      for (Eigen::Index i : members) {
        anchored = anchored || fixed[size_t(i)];
        offset += (adam(i) - p.elo(i)) / double(members.size());
      }
      if (anchored || members.size() < 2) continue;
      for (Eigen::Index i : members) shift[w.names[size_t(i)]] = offset;
      char text[200];
      std::snprintf(text, sizeof text,
                    "gauge gpteval3d: %zu free ratings moved by %+.3f Elo, to the mean GPTEval3D's Adam fit leaves "
                    "them at",
                    members.size(), offset);
      out.notes.push_back(text);
    }
    for (auto& [name, r] : out.ratings)
      if (shift.count(name)) r.elo = r.low = r.high = r.elo + shift[name];
  }
  for (const Game& g : games) {
    out.ratings[g.a].games += 1;
    out.ratings[g.b].games += 1;
    out.ratings[g.a].wins += g.result;
    out.ratings[g.b].wins += 1 - g.result;
  }
  if (s.resamples <= 0 || games.empty()) return out;
  std::map<std::string, std::vector<size_t>> by_prompt;
  for (size_t k = 0; k < games.size(); ++k) by_prompt[games[k].prompt].push_back(k);
  std::vector<const std::vector<size_t>*> prompts;
  for (const auto& [prompt, ks] : by_prompt) prompts.push_back(&ks);
  const BootstrapDraws draws(s.key, s.seed);
  std::map<std::string, std::vector<double>> samples;
  int helped = 0;
  for (int b = 0; b < s.resamples; ++b) {
    std::vector<Game> drawn;
    for (size_t pick : draws.resample(b, prompts.size()))
      for (size_t k : *prompts[pick]) drawn.push_back(games[k]);
    const WinMatrix wb = win_matrix(drawn, s.fixed);
    const PointFit pb = point_fit(wb, s.fixed);
    helped += pb.regularised;
    std::set<std::string> played;
    for (const Game& g : drawn) played.insert({g.a, g.b});
    for (size_t i = 0; i < wb.names.size(); ++i)
      if (played.count(wb.names[i]) && !s.fixed.count(wb.names[i]))
        samples[wb.names[i]].push_back(pb.elo(Eigen::Index(i)));
  }
  for (auto& [name, r] : out.ratings)
    if (const auto it = samples.find(name); it != samples.end() && !it->second.empty()) {
      std::tie(r.low, r.high) = percentile_interval(it->second, s.level);
      if (shift.count(name)) r.low += shift[name], r.high += shift[name];
    }
  if (helped > 0)
    out.notes.push_back(std::to_string(helped) + " of " + std::to_string(s.resamples) +
                        " bootstrap resamples were regularised the same way");
  return out;
}

}  // namespace atlas
