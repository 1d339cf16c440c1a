#pragma once
// The searches of the penalised segmentation over n analysed units (docs/changes.md,
// "PELT" and "Binary segmentation"), for any cost C(a, b) of the segment [a, b):
//  * optimal_partitioning: Jackson et al. (2005), F(t) = min_s F(s) + C(s, t) + beta,
//    O(n^2); the reference PELT must equal.
//  * pelt: Killick, Fearnhead & Eckley (2012), the same recursion with candidates s
//    pruned once F(s) + C(s, t) + K > F(t) (their Theorem 3.1, K from
//    C(s, t) + C(t, T) + K <= C(s, T)). With a minimum segment length L the argument
//    needs t itself to be a possible change before T, i.e. T >= t + L, so a candidate
//    found prunable at t leaves the set only at t + L: the result stays exact.
//    Candidates far above the minimum are parked behind a lower bound and evaluated
//    again only when it reaches the minimum (ParkedGroups; docs/changes.md "Parked
//    candidates"): the same result, without the m^2/2 work of a stationary stretch.
//  * binary_segmentation: Scott & Knott (1974), the split of largest cost reduction
//    first, while the reduction exceeds beta (and at most max_changes).
// Every minimum takes the first of equal values in ascending s, so that the searches
// agree to the last change point. Internal to analysis; tests and the benchmark use it.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace gyronoise::analysis::detail {

struct Partition {
  std::vector<long> changes;  ///< unit index where each new segment starts, ascending
  double cost = 0.0;          ///< sum of segment costs + beta per change
};

inline Partition backtrack(const std::vector<long>& last, const std::vector<double>& best,
                           long n) {
  Partition p;
  for (long t = last[static_cast<std::size_t>(n)]; t > 0; t = last[static_cast<std::size_t>(t)])
    p.changes.push_back(t);
  std::reverse(p.changes.begin(), p.changes.end());
  p.cost = best[static_cast<std::size_t>(n)];
  return p;
}

/// s can start a segment: the record's start, or after a first segment of >= L units.
inline bool admissible_start(long s, long min_segment) { return s == 0 || s >= min_segment; }

template <class Cost>
Partition optimal_partitioning(const Cost& cost, long n, long min_segment, double beta) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> best(static_cast<std::size_t>(n + 1), inf);
  std::vector<long> last(static_cast<std::size_t>(n + 1), 0);
  best[0] = -beta;
  for (long t = min_segment; t <= n; ++t) {
    for (long s = 0; s <= t - min_segment; ++s) {
      if (!admissible_start(s, min_segment)) continue;
      const double f = best[static_cast<std::size_t>(s)] + cost(s, t) + beta;
      if (f < best[static_cast<std::size_t>(t)]) {
        best[static_cast<std::size_t>(t)] = f;
        last[static_cast<std::size_t>(t)] = s;
      }
    }
  }
  return backtrack(last, best, n);
}

/// The candidate set of a cost without a vector kernel: one call per candidate.
template <class Cost>
class ScalarCandidates {
 public:
  explicit ScalarCandidates(const Cost& c) : cost_(&c) {}
  std::size_t size() const { return s_.size(); }
  void add(long s, double f) {
    s_.push_back(s);
    base_.push_back(f);
  }
  void compact(const std::vector<char>& keep) {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < s_.size(); ++i)
      if (keep[i]) {
        s_[kept] = s_[i];
        base_[kept++] = base_[i];
      }
    s_.resize(kept);
    base_.resize(kept);
  }
  void values(long t, std::vector<double>& out) const {
    out.resize(s_.size());
    for (std::size_t k = 0; k < s_.size(); ++k) out[k] = base_[k] + (*cost_)(s_[k], t);
  }

 private:
  const Cost* cost_;
  std::vector<long> s_;
  std::vector<double> base_;
};

template <class Cost>
auto candidate_set(const Cost& cost) {
  if constexpr (requires { typename Cost::Candidates; })
    return typename Cost::Candidates(cost);
  else
    return ScalarCandidates<Cost>(cost);
}

/// PELT's parked candidates (docs/changes.md, "Parked candidates"): starts far above
/// the minimum, not evaluated at every t but held with a lower bound: a start parked
/// at u with w = F(s) + C(s, u) has F(s) + C(s, T) >= w + C0(u, T) for every T > u,
/// C0 the cost without MBIC's log(n_i) (superadditive), since C(s, T) >= C(s, u) +
/// C0(u, T) for s < u < T (C0 superadditive, log(T - s) > log(u - s)). The starts
/// parked together form a group with that anchor u, sorted by w. Groups merge like a
/// binary counter (two of one level into one of the next), the older moved to the
/// younger anchor u' by w += C0(u, u'), valid since C0(u, T) >= C0(u, u') + C0(u', T):
/// a logarithmic number of groups, each start moved a logarithmic number of times
/// (every move loosens its bound by one split's likelihood gain).
class ParkedGroups {
 public:
  struct Entry {
    double w;
    long s;
    double f;  ///< F(s)
  };
  struct Group {
    long anchor;
    int level;
    std::vector<Entry> entries;  ///< ascending w; [next, end) still parked
    std::size_t next = 0;
    bool empty() const { return next == entries.size(); }
  };

  std::vector<Group>& groups() { return groups_; }

  /// A new group at anchor t; then merges while the two youngest share a level.
  template <class C0>
  void add_group(long t, std::vector<Entry> entries, const C0& c0) {
    std::sort(entries.begin(), entries.end(), [](const Entry& x, const Entry& y) { return x.w < y.w; });
    groups_.push_back({t, 0, std::move(entries), 0});
    while (groups_.size() >= 2 && groups_[groups_.size() - 2].level == groups_.back().level) {
      Group& older = groups_[groups_.size() - 2];
      Group& younger = groups_.back();
      const double move = c0(older.anchor, younger.anchor);
      std::vector<Entry> merged;
      merged.reserve(older.entries.size() - older.next + younger.entries.size() - younger.next);
      for (std::size_t k = older.next; k < older.entries.size(); ++k) {
        Entry e = older.entries[k];
        e.w += move;
        merged.push_back(e);
      }
      const auto middle = merged.size();
      merged.insert(merged.end(), younger.entries.begin() + static_cast<std::ptrdiff_t>(younger.next),
                    younger.entries.end());
      std::inplace_merge(merged.begin(), merged.begin() + static_cast<std::ptrdiff_t>(middle), merged.end(),
                         [](const Entry& x, const Entry& y) { return x.w < y.w; });
      Group joined{younger.anchor, younger.level + 1, std::move(merged), 0};
      groups_.pop_back();
      groups_.back() = std::move(joined);
    }
  }

 private:
  std::vector<Group> groups_;  ///< ascending anchors
};

/// Steps between two parkings, how far above the minimum (as a fraction of beta, and at
/// least 1) a candidate must be to be parked, and how far above the bar (as a fraction
/// of that gap) a scan of the parked ones wakes them: tuning only, the result does not
/// depend on them (docs/performance.md, "Segmentation").
inline constexpr long kParkEvery = 32;
inline constexpr double kParkGapOfBeta = 0.5;
inline constexpr double kUnparkSlackOfGap = 0.5;

/// What a PELT search did (for tests and the benchmark).
struct PeltStats {
  long evaluations = 0;  ///< cost evaluations of live candidates
  long parked = 0;       ///< candidates parked (each time)
  long unparked = 0;     ///< parked candidates made live again
};

/// prune_constant: K of the pruning rule (0 for a cost with C(s,t) + C(t,T) <= C(s,T)).
/// Besides pruning, candidates far above the minimum are parked (ParkedGroups) when
/// the cost has unpenalised(); a parked one comes back when its bound reaches the
/// minimum of the evaluated ones (within a rounding margin), so the minimum, its
/// argument and the ties are those of the full recursion.
template <class Cost>
Partition pelt(const Cost& cost, long n, long min_segment, double beta, double prune_constant,
               PeltStats* stats = nullptr) {
  PeltStats counted;
  constexpr bool can_park = requires { cost.unpenalised(0L, 1L); };
  const double park_gap = std::max(kParkGapOfBeta * beta, 1.0);
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> best(static_cast<std::size_t>(n + 1), inf);
  std::vector<long> last(static_cast<std::size_t>(n + 1), 0);
  const long never = std::numeric_limits<long>::max();
  // The live candidates (evaluated at every t); the first T each cannot be optimal for.
  auto candidates = candidate_set(cost);
  std::vector<long> starts{0}, leaves_at{never};
  ParkedGroups parked;
  std::vector<char> keep;
  long next_leave = never;  // the smallest leaves_at
  std::vector<double> values;  // F(s) + C(s, t) of each live candidate
  // Keeps the live candidates whose flag in `keep` is set, in order.
  const auto compact_live = [&] {
    candidates.compact(keep);
    std::size_t kept = 0;
    for (std::size_t k = 0; k < starts.size(); ++k)
      if (keep[k]) {
        starts[kept] = starts[k];
        leaves_at[kept++] = leaves_at[k];
      }
    starts.resize(kept);
    leaves_at.resize(kept);
  };
  const auto remove_leaving = [&](long t) {
    keep.assign(starts.size(), 1);
    for (std::size_t k = 0; k < starts.size(); ++k) keep[k] = leaves_at[k] > t;
    compact_live();
    next_leave = never;
    for (long l : leaves_at) next_leave = std::min(next_leave, l);
  };
  const auto make_live = [&](long s, double f, long leave) {
    starts.push_back(s);
    leaves_at.push_back(leave);
    candidates.add(s, f);
    next_leave = std::min(next_leave, leave);
  };
  const auto c0 = [&](long a, long b) {
    if constexpr (can_park) return cost.unpenalised(a, b);
    return 0.0;
  };
  // Parked candidates whose bound at t reaches `level` become live again.
  const auto unpark_below = [&](long t, double level) {
    bool woke = false;
    for (auto& g : parked.groups()) {
      if (g.empty()) continue;
      const double offset = c0(g.anchor, t);
      // Rounding margin on the bound (the costs are sums of many terms).
      const double bar = level + 1e-8 * (std::abs(level) + std::abs(offset) + 1.0) - offset;
      if (!(g.entries[g.next].w <= bar)) continue;
      // Those within a slack of the bar wake too, so that the group is not due again at
      // the next t (waking more is always safe).
      const double wake = bar + kUnparkSlackOfGap * park_gap;
      for (; !g.empty() && g.entries[g.next].w <= wake; ++g.next) {
        make_live(g.entries[g.next].s, g.entries[g.next].f, never);
        ++counted.unparked;
      }
      woke = true;
    }
    return woke;
  };
  // Live candidates far above the minimum at t (values known, none marked to leave) are
  // parked in a new group anchored at t, w = their value.
  std::vector<ParkedGroups::Entry> leaving;
  const auto park = [&](long t, double value_best) {
    if constexpr (can_park) {
      leaving.clear();
      keep.assign(starts.size(), 1);
      for (std::size_t k = 0; k < starts.size(); ++k)
        if (values[k] > value_best + park_gap && leaves_at[k] == never) {
          keep[k] = 0;
          leaving.push_back({values[k], starts[k], best[static_cast<std::size_t>(starts[k])]});
        }
      if (leaving.empty()) return;
      counted.parked += static_cast<long>(leaving.size());
      parked.add_group(t, leaving, c0);
      compact_live();
    }
  };
  best[0] = -beta;
  candidates.add(0, best[0]);
  for (long t = min_segment; t <= n; ++t) {
    const long newcomer = t - min_segment;
    if (newcomer >= min_segment) make_live(newcomer, best[static_cast<std::size_t>(newcomer)], never);
    if (t >= next_leave) remove_leaving(t);  // some candidates leave now
    candidates.values(t, values);
    counted.evaluations += static_cast<long>(values.size());
    double value_min = inf;
    for (double v : values) value_min = std::min(value_min, v);
    if (unpark_below(t, value_min)) {
      candidates.values(t, values);
      counted.evaluations += static_cast<long>(values.size());
    }
    // The minimum of F(s) + C(s, t) + beta, the first s of equal values.
    double f_best = inf;
    long s_best = 0;
    for (std::size_t k = 0; k < starts.size(); ++k) {
      const double f = values[k] + beta;
      if (f < f_best || (f == f_best && starts[k] < s_best)) {
        f_best = f;
        s_best = starts[k];
      }
    }
    best[static_cast<std::size_t>(t)] = f_best;
    last[static_cast<std::size_t>(t)] = s_best;
    // A margin of rounding keeps a candidate that ties to the last bits.
    const double bar = f_best + 1e-9 * (std::abs(f_best) + 1.0);
    for (std::size_t k = 0; k < starts.size(); ++k)
      if (leaves_at[k] == never && values[k] + prune_constant > bar) {
        leaves_at[k] = t + min_segment;
        next_leave = std::min(next_leave, leaves_at[k]);
      }
    if (t % kParkEvery == 0) park(t, f_best - beta);
  }
  if (stats) *stats = counted;
  return backtrack(last, best, n);
}

struct BestSplit {
  long at = -1;        ///< -1: the segment cannot be split
  double gain = 0.0;   ///< C(a, b) - C(a, at) - C(at, b)
};

template <class Cost>
BestSplit best_split(const Cost& cost, long a, long b, long min_segment) {
  BestSplit best;
  const double whole = cost(a, b);
  for (long s = a + min_segment; s <= b - min_segment; ++s) {
    const double gain = whole - cost(a, s) - cost(s, b);
    if (best.at < 0 || gain > best.gain) best = {s, gain};
  }
  return best;
}

/// max_changes <= 0: no limit but the penalty.
template <class Cost>
Partition binary_segmentation(const Cost& cost, long n, long min_segment, double beta,
                              int max_changes) {
  struct Piece {
    long a, b;
    BestSplit split;
  };
  std::vector<Piece> pieces{{0, n, best_split(cost, 0, n, min_segment)}};
  Partition p;
  while (max_changes <= 0 || static_cast<int>(p.changes.size()) < max_changes) {
    std::size_t pick = pieces.size();
    for (std::size_t k = 0; k < pieces.size(); ++k)
      if (pieces[k].split.at >= 0 && (pick == pieces.size() || pieces[k].split.gain > pieces[pick].split.gain))
        pick = k;
    if (pick == pieces.size() || !(pieces[pick].split.gain > beta)) break;
    const Piece parent = pieces[pick];
    const long s = parent.split.at;
    p.changes.push_back(s);
    pieces[pick] = {parent.a, s, best_split(cost, parent.a, s, min_segment)};
    pieces.push_back({s, parent.b, best_split(cost, s, parent.b, min_segment)});
  }
  std::sort(p.changes.begin(), p.changes.end());
  long a = 0;
  for (long s : p.changes) {
    p.cost += cost(a, s) + beta;
    a = s;
  }
  p.cost += cost(a, n);
  return p;
}

}  // namespace gyronoise::analysis::detail
