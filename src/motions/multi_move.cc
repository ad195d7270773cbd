#include "archimedes/motions/multi_move.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <unordered_map>
#include <unordered_set>

#include "archimedes/core/names.h"
#include "archimedes/kernels/directions.h"
#include "archimedes/kernels/translation_gap.h"
#include "archimedes/planning/plan_text.h"

namespace archimedes {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNever = std::numeric_limits<double>::infinity();

std::uint64_t Mix(std::uint64_t h, std::uint64_t v) {
  return (h ^ (v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2)));
}

// Every part's surface projected along every direction, and the distances between pairs at the
// relative offsets met so far (a configuration differs from its neighbours in few pairs).
class MoveGeometry {
 public:
  MoveGeometry(const Assembly& assembly, const MultiMoveRequest& request)
      : request_(request), parts_(static_cast<int>(assembly.parts.size())), assembly_(assembly) {
    Bounds all;
    for (const Part& p : assembly.parts) all.Extend(p.mesh.bounds());
    const double scale = std::max(all.size().maxCoeff(), 1e-300);
    quantum_ = std::max(request.tolerance, 1e-12 * scale) / 4;
    const int directions = static_cast<int>(request.directions.size());
    frames_.resize(directions);
    for (int d = 0; d < directions; ++d) {
      Frame& f = frames_[d];
      f.d = request.directions[d].normalized();
      kernels::OrthonormalFrame(f.d, f.u, f.v);
    }
    // Projected as the search first needs them: a large product's parts in every direction
    // would not fit (a 400,000-triangle model in 26 directions is over a gigabyte).
    surfaces_.resize(static_cast<std::size_t>(directions) * parts_);
    scale_ = scale;
    for (const Part& p : assembly.parts) bounds_.push_back(p.mesh.bounds());
    for (const Frame& f : frames_) {
      symmetric_ = symmetric_ && std::any_of(frames_.begin(), frames_.end(), [&](const Frame& e) {
                     return (f.d + e.d).norm() < 1e-9;
                   });
    }
  }

  // Whether every direction's opposite is in the set.
  bool Symmetric() const { return symmetric_; }

  const Vec3& Direction(int d) const { return frames_[d].d; }
  const Bounds& PartBounds(int p) const { return bounds_[p]; }
  std::int64_t Quantize(double x) const { return std::llround(x / quantum_); }

  // How far part a, at `offset_a`, can move along d before it meets part b at `offset_b`.
  double Distance(int d, int a, int b, const Vec3& offset_a, const Vec3& offset_b) {
    const Vec3 relative = offset_a - offset_b;
    Key key{d, a, b, Quantize(relative.x()), Quantize(relative.y()), Quantize(relative.z())};
    if (const auto it = cache_.find(key); it != cache_.end()) return it->second;
    if (cache_.size() >= kCacheLimit) cache_.clear();  // bounded memory: start afresh
    const Frame& f = frames_[d];
    const double distance = kernels::ContactDistance(
        Surface(d, a), Eigen::Vector3d(relative.dot(f.u), relative.dot(f.v), relative.dot(f.d)),
        Surface(d, b), request_.tolerance);
    cache_.emplace(key, distance);
    return distance;
  }

  // The distances in (tol, limit) along d at which a face of a normal to d comes level with
  // one of b's.
  void Alignments(int d, int a, int b, const Vec3& offset_a, const Vec3& offset_b, double limit,
                  std::vector<double>& out) const {
    const double shift = (offset_b - offset_a).dot(frames_[d].d);
    for (const double za : Surface(d, a).face_depths) {
      for (const double zb : Surface(d, b).face_depths) {
        const double t = zb + shift - za;
        if (t > request_.tolerance && t < limit - request_.tolerance) out.push_back(t);
      }
    }
  }

 private:
  static constexpr std::size_t kCacheLimit = 4'000'000;  // about 300 MB of entries
  struct Frame {
    Vec3 d, u, v;
  };
  struct Key {
    int d, a, b;
    std::int64_t x, y, z;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = Mix(Mix(Mix(0, k.d), k.a), k.b);
      return Mix(Mix(Mix(h, k.x), k.y), k.z);
    }
  };
  const kernels::ProjectedSurface& Surface(int d, int p) const {
    std::unique_ptr<kernels::ProjectedSurface>& s =
        surfaces_[static_cast<std::size_t>(d) * parts_ + p];
    if (!s) {
      const TriangleMesh& mesh = assembly_.parts[p].mesh;
      const Frame& f = frames_[d];
      s = std::make_unique<kernels::ProjectedSurface>(
          kernels::ProjectSurface(mesh.vertices, mesh.triangles, f.d, f.u, f.v, scale_));
    }
    return *s;
  }

  const MultiMoveRequest& request_;
  int parts_;
  double quantum_ = 1;
  bool symmetric_ = true;
  std::vector<Frame> frames_;
  const Assembly& assembly_;
  double scale_ = 1;
  mutable std::vector<std::unique_ptr<kernels::ProjectedSurface>> surfaces_;
  std::vector<Bounds> bounds_;
  std::unordered_map<Key, double, KeyHash> cache_;
};

// One breadth-first search: from a group's configuration to its first removal.
class FirstRemovalSearch {
 public:
  FirstRemovalSearch(MoveGeometry& geometry, const MultiMoveRequest& request,
                     const std::vector<int>& group, Clock::time_point end, std::size_t& states)
      : geometry_(geometry), request_(request), group_(group), end_(end), states_(states) {}

  struct Outcome {
    bool found = false, cut = false;
    std::string stopped_by;
    std::vector<Motion> moves;  // ending with the removal
    std::vector<Vec3> offsets;  // the group's offsets when the removal is made (before it)
    std::vector<int> removed;   // positions in the group
  };

  Outcome Run(const std::vector<Vec3>& start) {
    Outcome out;
    nodes_.push_back(Node{start, -1, Motion{}});
    visited_.insert(KeyOf(start));
    const int k = static_cast<int>(group_.size());
    const int dirs = static_cast<int>(request_.directions.size());
    // Each ordered pair's distance along each direction at the node's configuration, found as
    // the groups ask for it (kept per node while the table stays small; the geometry's cache
    // holds them across nodes).
    const bool memo = static_cast<std::size_t>(dirs) * k * k <= (std::size_t{1} << 20);
    std::vector<double> distance(memo ? static_cast<std::size_t>(dirs) * k * k : 0);
    std::vector<double> candidates;
    for (std::size_t q = 0; q < nodes_.size(); ++q) {
      if (Clock::now() > end_) return Cut(out, "time");
      const std::vector<Vec3> offsets = nodes_[q].offsets;
      std::fill(distance.begin(), distance.end(), std::numeric_limits<double>::quiet_NaN());
      const auto pair_distance = [&](int d, int i, int j) {
        if (!memo) return geometry_.Distance(d, group_[i], group_[j], offsets[i], offsets[j]);
        double& slot = distance[(static_cast<std::size_t>(d) * k + i) * k + j];
        if (std::isnan(slot))
          slot = geometry_.Distance(d, group_[i], group_[j], offsets[i], offsets[j]);
        return slot;
      };
      for (const std::vector<int>& moving : Groups(k)) {
        // A large group's node is long: the clock is read per group, not per node only.
        if (Clock::now() > end_) return Cut(out, "time");
        std::vector<char> in(k, 0);
        for (int i : moving) in[i] = 1;
        for (int d = 0; d < dirs; ++d) {
          double free = kNever;
          for (int i : moving) {
            for (int j = 0; j < k && free > 0; ++j) {
              if (!in[j]) free = std::min(free, pair_distance(d, i, j));
            }
          }
          if (free <= 0) continue;
          if (free == kNever) {
            out.found = true;
            out.offsets = offsets;
            out.removed = moving;
            Motion removal = MakeMotion(moving, d, ClearingDistance(moving, in, offsets, d), true);
            out.moves = Path(q);
            out.moves.push_back(std::move(removal));
            return out;
          }
          candidates.assign(1, free);
          for (int i : moving) {
            for (int j = 0; j < k; ++j) {
              if (!in[j])
                geometry_.Alignments(d, group_[i], group_[j], offsets[i], offsets[j], free,
                                     candidates);
            }
          }
          std::sort(candidates.begin(), candidates.end());
          candidates.erase(
              std::unique(candidates.begin(), candidates.end(),
                          [&](double x, double y) { return y - x <= request_.tolerance; }),
              candidates.end());
          for (const double t : candidates) {
            std::vector<Vec3> next = offsets;
            for (int i : moving) next[i] += t * geometry_.Direction(d);
            if (!visited_.insert(KeyOf(next)).second) continue;
            if (++states_ > request_.max_states) return Cut(out, "states");
            nodes_.push_back(
                Node{std::move(next), static_cast<int>(q), MakeMotion(moving, d, t, false)});
          }
        }
      }
    }
    return out;  // no removal from any reachable configuration: proven stuck
  }

 private:
  struct Node {
    std::vector<Vec3> offsets;
    int parent;
    Motion move;  // the move that led here
  };

  Outcome& Cut(Outcome& out, const char* why) {
    out.cut = true;
    out.stopped_by = why;
    return out;
  }

  // The groups that may move: all subsets for small groups (without the first part when every
  // direction's opposite is in the set: moving the rest the other way is the same move), else
  // one part or all but one.
  const std::vector<std::vector<int>>& Groups(int k) {
    if (!groups_.empty()) return groups_;
    if (k <= request_.all_subsets_up_to) {
      for (std::uint32_t mask = 1; mask + 1 < (1u << k); ++mask) {
        if (geometry_.Symmetric() && (mask & 1)) continue;
        std::vector<int> g;
        for (int i = 0; i < k; ++i) {
          if (mask >> i & 1) g.push_back(i);
        }
        groups_.push_back(std::move(g));
      }
    } else {
      for (int i = 0; i < k; ++i) {
        groups_.push_back({i});
        std::vector<int> rest;
        for (int j = 0; j < k; ++j) {
          if (j != i) rest.push_back(j);
        }
        groups_.push_back(std::move(rest));
      }
    }
    return groups_;
  }

  Motion MakeMotion(const std::vector<int>& moving, int d, double t, bool removal) const {
    Motion m;
    for (int i : moving) m.parts.push_back(group_[i]);
    m.direction = d;
    m.distance = t;
    m.removal = removal;
    return m;
  }

  // How far the moving parts go along d until their bounds clear the others'.
  double ClearingDistance(const std::vector<int>& moving, const std::vector<char>& in,
                          const std::vector<Vec3>& offsets, int d) const {
    const Vec3& dir = geometry_.Direction(d);
    double back = kNever, front = -kNever;
    const auto extent = [&](int i, double& lo, double& hi) {
      const Bounds& b = geometry_.PartBounds(group_[i]);
      lo = kNever;
      hi = -kNever;
      for (int corner = 0; corner < 8; ++corner) {
        const Vec3 p((corner & 1 ? b.max : b.min).x(), (corner & 2 ? b.max : b.min).y(),
                     (corner & 4 ? b.max : b.min).z());
        const double s = (p + offsets[i]).dot(dir);
        lo = std::min(lo, s);
        hi = std::max(hi, s);
      }
    };
    for (int i : moving) {
      double lo, hi;
      extent(i, lo, hi);
      back = std::min(back, lo);
    }
    for (int j = 0; j < static_cast<int>(group_.size()); ++j) {
      if (in[j]) continue;
      double lo, hi;
      extent(j, lo, hi);
      front = std::max(front, hi);
    }
    return std::max(front - back, 0.0) + request_.tolerance;
  }

  std::vector<Motion> Path(std::size_t q) const {
    std::vector<Motion> path;
    for (int at = static_cast<int>(q); nodes_[at].parent >= 0; at = nodes_[at].parent)
      path.push_back(nodes_[at].move);
    std::reverse(path.begin(), path.end());
    return path;
  }

  // Offsets relative to the first part, on the tolerance's grid.
  std::string KeyOf(const std::vector<Vec3>& offsets) const {
    std::string key;
    key.reserve(offsets.size() * 3 * sizeof(std::int64_t));
    for (const Vec3& o : offsets) {
      const Vec3 relative = o - offsets[0];
      for (int c = 0; c < 3; ++c) {
        const std::int64_t q = geometry_.Quantize(relative[c]);
        key.append(reinterpret_cast<const char*>(&q), sizeof q);
      }
    }
    return key;
  }

  MoveGeometry& geometry_;
  const MultiMoveRequest& request_;
  const std::vector<int>& group_;
  Clock::time_point end_;
  std::size_t& states_;
  std::vector<Node> nodes_;
  std::unordered_set<std::string> visited_;
  std::vector<std::vector<int>> groups_;
};

}  // namespace

MultiMoveResult PlanMultiMove(const Assembly& assembly, const MultiMoveRequest& request) {
  MultiMoveResult result;
  const auto end =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(std::min(request.max_seconds, 1e7)));
  MoveGeometry geometry(assembly, request);
  // Groups still together, each with its parts' offsets; the first search is the level's.
  struct Pending {
    std::vector<int> parts;
    std::vector<Vec3> offsets;
  };
  std::vector<Pending> pending;
  if (assembly.parts.size() > 1) {
    Pending all;
    for (int p = 0; p < static_cast<int>(assembly.parts.size()); ++p) all.parts.push_back(p);
    all.offsets.assign(all.parts.size(), Vec3::Zero());
    pending.push_back(std::move(all));
  }
  bool first = true;
  result.found = true;
  while (!pending.empty()) {
    Pending group = std::move(pending.back());
    pending.pop_back();
    FirstRemovalSearch search(geometry, request, group.parts, end, result.states);
    const FirstRemovalSearch::Outcome outcome = search.Run(group.offsets);
    if (first) {
      result.optimal = !outcome.cut;
      result.first_removal_moves = outcome.found ? static_cast<int>(outcome.moves.size()) : 0;
      first = false;
    }
    if (!outcome.found) {
      result.found = false;
      result.stopped_by = outcome.stopped_by;
      break;
    }
    result.motions.insert(result.motions.end(), outcome.moves.begin(), outcome.moves.end());
    // Each side on its own, from where the removal left it.
    std::vector<char> removed(group.parts.size(), 0);
    for (int i : outcome.removed) removed[i] = 1;
    Pending sides[2];
    for (std::size_t i = 0; i < group.parts.size(); ++i) {
      sides[removed[i] ? 1 : 0].parts.push_back(group.parts[i]);
      sides[removed[i] ? 1 : 0].offsets.push_back(outcome.offsets[i]);
    }
    for (Pending& side : sides) {
      if (side.parts.size() > 1) pending.push_back(std::move(side));
    }
  }
  if (!result.found) result.motions.clear();
  return result;
}

std::string FormatMotion(const Motion& motion, const std::vector<std::string>& names,
                         const std::vector<Vec3>& directions) {
  std::string parts;
  for (int p : motion.parts) parts += (parts.empty() ? "" : " ") + QuoteName(names[p]);
  const std::string by = planning::FormatDirection(directions[motion.direction].normalized());
  return motion.removal
             ? fmt::format("(remove {} by {})", parts, by)
             : fmt::format("(move {} by {} distance {:.6g})", parts, by, motion.distance);
}

}  // namespace archimedes
