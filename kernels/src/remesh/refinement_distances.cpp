#include "refinement_distances.h"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include "hexflow/engine/parallel.h"
#include "hexflow/engine/surface_samples.h"

namespace hexflow::kernels::detail {

namespace {
using Range = oneapi::tbb::blocked_range<std::size_t>;
}  // namespace

TriKey TriKey::of(const Tri& t) {
  std::array<index_t, 3> s = t;
  std::sort(s.begin(), s.end());
  return {s[0], s[1], s[2]};
}

std::size_t TriKeyHash::operator()(const TriKey& k) const {
  std::uint64_t h = (std::uint64_t{k.a} << 32 | k.b) * 0x9E3779B97F4A7C15ull;
  h ^= (h >> 29) + std::uint64_t{k.c} * 0xBF58476D1CE4E5B9ull;
  return static_cast<std::size_t>(h ^ (h >> 32));
}

void SampleToBorder::update(const std::vector<Tri>& tris, const TriangleBvh& tree, double epsilon) {
  std::unordered_set<TriKey, TriKeyHash> alive;
  if (!first_) {
    alive.reserve(tris.size());
    for (const Tri& t : tris) alive.insert(TriKey::of(t));
  } else {
    bound_.assign(samples_.size(), 0);
    nearest_.assign(samples_.size(), TriKey{kInvalid, kInvalid, kInvalid});
  }
  const bool all = first_;
  measured_.assign(samples_.size(), 0);
  oneapi::tbb::parallel_for(Range(0, samples_.size(), kGrainQuery), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      if (!all && bound_[i] <= epsilon && alive.count(nearest_[i])) continue;
      const ClosestPoint cp = tree.closest_point(samples_[i]);
      bound_[i] = std::sqrt(cp.sq_dist);
      nearest_[i] = cp.tri == kInvalid ? TriKey{kInvalid, kInvalid, kInvalid} : TriKey::of(tris[cp.tri]);
      measured_[i] = 1;
    }
  });
  first_ = false;
}

double SampleToBorder::exact_max(const std::vector<Tri>& tris, const TriangleBvh& tree) {
  auto max_where = [&](auto keep) {
    return oneapi::tbb::parallel_reduce(
        Range(0, bound_.size(), kGrainCheap), 0.0,
        [&](const Range& r, double m) {
          for (std::size_t i = r.begin(); i != r.end(); ++i)
            if (keep(i)) m = std::max(m, bound_[i]);
          return m;
        },
        [](double a, double b) { return std::max(a, b); });
  };
  const double exact = max_where([&](std::size_t i) { return measured_[i] != 0; });
  // A kept bound is at least the sample's distance now: at or below `exact` it cannot win.
  oneapi::tbb::parallel_for(Range(0, bound_.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i)
      if (!measured_[i] && bound_[i] > exact) {
        const ClosestPoint cp = tree.closest_point(samples_[i]);
        bound_[i] = std::sqrt(cp.sq_dist);
        nearest_[i] = cp.tri == kInvalid ? TriKey{kInvalid, kInvalid, kInvalid} : TriKey::of(tris[cp.tri]);
        measured_[i] = 2;
      }
  });
  return std::max(exact, max_where([&](std::size_t i) { return measured_[i] == 2; }));
}

double SampleToBorder::max() const {
  return oneapi::tbb::parallel_reduce(
      Range(0, bound_.size(), kGrainCheap), 0.0,
      [&](const Range& r, double m) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) m = std::max(m, bound_[i]);
        return m;
      },
      [](double a, double b) { return std::max(a, b); });
}

void BorderToSurface::update(const std::vector<Vec3>& seeds, const std::vector<Tri>& tris, const TriangleBvh& surface,
                             double epsilon) {
  std::vector<TriKey> keys(tris.size());
  oneapi::tbb::parallel_for(Range(0, tris.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t t = r.begin(); t != r.end(); ++t) keys[t] = TriKey::of(tris[t]);
  });
  std::vector<Tri> fresh;
  std::vector<std::size_t> fresh_of;  // index in tris
  for (std::size_t t = 0; t < tris.size(); ++t)
    if (!entries_.count(keys[t])) {
      fresh.push_back(tris[t]);
      fresh_of.push_back(t);
    }
  // A fresh triangle's samples are contiguous (sample_triangle_interiors fills them triangle by
  // triangle): its entry is one pass over its own range, in parallel over triangles.
  const OwnedSamples s = sample_triangle_interiors(seeds, fresh, epsilon);
  std::vector<std::size_t> first(fresh.size() + 1, s.tri.size());
  for (std::size_t i = s.tri.size(); i-- > 0;) first[s.tri[i]] = i;
  for (std::size_t f = fresh.size(); f-- > 0;) first[f] = std::min(first[f], first[f + 1]);
  std::vector<Entry> made(fresh.size());
  oneapi::tbb::parallel_for(Range(0, fresh.size(), 16), [&](const Range& r) {
    for (std::size_t f = r.begin(); f != r.end(); ++f)
      for (std::size_t i = first[f]; i != first[f + 1]; ++i) {
        const ClosestPoint cp = surface.closest_point(s.points[i]);
        const double d = std::sqrt(cp.sq_dist);
        made[f].max = std::max(made[f].max, d);
        if (d > epsilon) made[f].far.push_back({d, cp.point});
      }
  });
  std::unordered_map<TriKey, Entry, TriKeyHash> next;
  next.reserve(tris.size());
  for (std::size_t f = 0; f < fresh.size(); ++f) next.emplace(keys[fresh_of[f]], std::move(made[f]));
  for (std::size_t t = 0; t < tris.size(); ++t)
    if (auto it = entries_.find(keys[t]); it != entries_.end()) next.emplace(keys[t], std::move(it->second));
  entries_ = std::move(next);
  far_.clear();
  max_ = 0;
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const Entry& e = entries_.at(keys[t]);
    max_ = std::max(max_, e.max);
    far_.insert(far_.end(), e.far.begin(), e.far.end());
  }
}

}  // namespace hexflow::kernels::detail
