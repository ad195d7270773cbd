#include "archimedes/model/translated_pairs.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>
#include <utility>

namespace archimedes {

std::size_t TranslatedPairs::KeyHash::operator()(const Key& k) const {
  std::size_t h = std::hash<long long>()(k.dx);
  for (const long long v :
       {k.dy, k.dz, static_cast<long long>(k.class_a), static_cast<long long>(k.class_b)}) {
    h = h * 0x9e3779b97f4a7c15ull + std::hash<long long>()(v);
  }
  return h;
}

TranslatedPairs::TranslatedPairs(const std::vector<Part>& parts, bool enabled,
                                 const Traits& traits) {
  if (!enabled || parts.empty()) return;
  const int n = static_cast<int>(parts.size());
  Bounds model;
  for (const Part& p : parts) model.Extend(p.bounds);
  step_ = std::ldexp(1.0, std::ilogb(std::max(model.diagonal(), 1e-300)) - kGridBits);
  std::vector<const TriangleMesh*> meshes;
  for (const Part& p : parts) meshes.push_back(&p.mesh);
  const TranslatedShapes shapes = FindTranslatedShapes(meshes, kGridBits);
  anchor_ = shapes.offset_of;
  std::map<std::pair<int, std::vector<double>>, int> ids;
  std::vector<int> classes(n);
  for (int p = 0; p < n; ++p) {
    std::pair<int, std::vector<double>> key{shapes.shape_of[p], traits(p, *this)};
    classes[p] = ids.try_emplace(std::move(key), static_cast<int>(ids.size())).first->second;
  }
  class_ = std::move(classes);  // enabled() from here on
}

TranslatedPairs::Key TranslatedPairs::Of(int a, int b) const {
  const Vec3 offset = (anchor_[b] - anchor_[a]) / step_;
  return {class_[a], class_[b], std::llround(offset.x()), std::llround(offset.y()),
          std::llround(offset.z())};
}

Vec3 TranslatedPairs::OnGrid(int p, const Vec3& point) const {
  return ((point - anchor_[p]) / step_).array().round();
}

std::vector<std::size_t> FirstAlike(
    const TranslatedPairs& pairs, std::size_t count,
    const std::function<std::pair<int, int>(std::size_t)>& pair_at) {
  std::vector<std::size_t> first(count);
  std::unordered_map<TranslatedPairs::Key, std::size_t, TranslatedPairs::KeyHash> seen;
  for (std::size_t i = 0; i < count; ++i) {
    first[i] = i;
    if (!pairs.enabled()) continue;
    const auto [a, b] = pair_at(i);
    first[i] = seen.try_emplace(pairs.Of(a, b), i).first->second;
  }
  return first;
}

}  // namespace archimedes
