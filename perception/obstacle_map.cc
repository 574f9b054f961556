#include "perception/obstacle_map.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "model/atomic_file.h"

namespace perception {

struct ObstacleMap::Impl {
  explicit Impl(double resolution) : tree(resolution) {}
  octomap::OcTree tree;
};

// Gives BuildObstacleMap and LoadObstacleVoxels the tree behind an ObstacleMap.
struct ObstacleMapBuilder {
  static octomap::OcTree& Tree(ObstacleMap& map) { return map.impl_->tree; }
  static const octomap::OcTree& Tree(const ObstacleMap& map) { return map.impl_->tree; }
};

namespace internal {
namespace {

std::string Bad(const std::string& field, double value, const std::string& rule) {
  return "ObstacleMapOptions: " + field + " must be " + rule + "; got " + std::to_string(value);
}

octomap::point3d ToOcto(const Eigen::Vector3d& p) {
  return octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()),
                          static_cast<float>(p.z()));
}
Eigen::Vector3d FromOcto(const octomap::point3d& p) { return {p.x(), p.y(), p.z()}; }

// (z, y, x) order, as KeyMarks reads its bitmap.
bool KeyLess(const octomap::OcTreeKey& a, const octomap::OcTreeKey& b) {
  for (int i = 2; i >= 0; --i)
    if (a[i] != b[i]) return a[i] < b[i];
  return false;
}

// A set of keys inside a box of keys: a bitmap when the box is small enough (no hashing, and
// read out in key order for free), else a hash set sorted on read.
class KeyMarks {
 public:
  KeyMarks(const octomap::OcTreeKey& lo, const octomap::OcTreeKey& hi) : lo_(lo) {
    for (int i = 0; i < 3; ++i) dims_[i] = static_cast<int64_t>(hi[i]) - lo[i] + 1;
    const int64_t total = dims_[0] * dims_[1] * dims_[2];
    dense_ = total <= kMaxDenseKeys;
    if (dense_) bits_.assign(static_cast<size_t>((total + 63) / 64), 0);
  }
  void Insert(const octomap::OcTreeKey& k) {
    if (!dense_) {
      set_.insert(k);
      return;
    }
    const int64_t v = Index(k);
    bits_[v >> 6] |= uint64_t{1} << (v & 63);
  }
  // In (z, y, x) order.
  std::vector<octomap::OcTreeKey> Sorted() const {
    std::vector<octomap::OcTreeKey> out;
    if (!dense_) {
      out.assign(set_.begin(), set_.end());
      std::sort(out.begin(), out.end(), KeyLess);
      return out;
    }
    for (size_t w = 0; w < bits_.size(); ++w) {
      for (uint64_t b = bits_[w]; b != 0; b &= b - 1) {
        const int64_t v = static_cast<int64_t>(w) * 64 + __builtin_ctzll(b);
        const int64_t x = v % dims_[0], y = (v / dims_[0]) % dims_[1],
                      z = v / (dims_[0] * dims_[1]);
        out.emplace_back(static_cast<octomap::key_type>(lo_[0] + x),
                         static_cast<octomap::key_type>(lo_[1] + y),
                         static_cast<octomap::key_type>(lo_[2] + z));
      }
    }
    return out;
  }

 private:
  static constexpr int64_t kMaxDenseKeys = int64_t{1} << 28;  // 32 MB of bits
  int64_t Index(const octomap::OcTreeKey& k) const {
    return (k[0] - lo_[0]) + dims_[0] * ((k[1] - lo_[1]) + dims_[1] * (k[2] - lo_[2]));
  }
  octomap::OcTreeKey lo_;
  std::array<int64_t, 3> dims_{};
  bool dense_ = false;
  std::vector<uint64_t> bits_;
  octomap::KeySet set_;
};

// The occupied leaves of `tree`, each split into cubes of the finest resolution, centres in
// `out`, filtered by `roi` when set.
void OccupiedCentres(const octomap::OcTree& tree, const std::optional<Eigen::AlignedBox3d>& roi,
                     std::vector<Eigen::Vector3d>* out) {
  const double res = tree.getResolution();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double size = it.getSize();
    const int n = std::max(1, static_cast<int>(std::lround(size / res)));
    const Eigen::Vector3d corner =
        FromOcto(it.getCoordinate()) - Eigen::Vector3d::Constant(0.5 * size);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) {
          const Eigen::Vector3d c = corner + res * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
          if (!roi || roi->contains(c)) out->push_back(c);
        }
  }
}

void SortCentres(std::vector<Eigen::Vector3d>* c) {
  std::sort(c->begin(), c->end(), [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
}

}  // namespace
}  // namespace internal

ObstacleMap::ObstacleMap(double resolution) {
  if (!std::isfinite(resolution) || resolution <= 0) {
    throw std::invalid_argument("ObstacleMap: resolution must be finite and > 0; got " +
                                std::to_string(resolution));
  }
  impl_ = std::make_unique<Impl>(resolution);
}
ObstacleMap::~ObstacleMap() = default;
ObstacleMap::ObstacleMap(ObstacleMap&&) noexcept = default;
ObstacleMap& ObstacleMap::operator=(ObstacleMap&&) noexcept = default;

double ObstacleMap::resolution() const { return impl_->tree.getResolution(); }

Occupancy ObstacleMap::At(const Eigen::Vector3d& p_C) const {
  octomap::OcTreeKey key;
  if (!impl_->tree.coordToKeyChecked(internal::ToOcto(p_C), key)) return Occupancy::kUnknown;
  const octomap::OcTreeNode* node = impl_->tree.search(key);
  if (node == nullptr) return Occupancy::kUnknown;
  return impl_->tree.isNodeOccupied(node) ? Occupancy::kOccupied : Occupancy::kFree;
}

size_t ObstacleMap::num_leaves() const { return impl_->tree.getNumLeafNodes(); }

model::OccupiedVoxels ObstacleMap::OccupiedLeaves() const {
  model::OccupiedVoxels v;
  v.resolution = resolution();
  internal::OccupiedCentres(impl_->tree, std::nullopt, &v.centers_W);
  internal::SortCentres(&v.centers_W);
  return v;
}

void ObstacleMap::WriteBt(const std::string& path) const {
  model::WriteFileAtomically(
      path,
      [&](std::ostream& out) {
        if (!impl_->tree.writeBinaryConst(out)) {
          throw std::runtime_error(path + ": OctoMap could not write the octree");
        }
      },
      /*binary=*/true);
}

bool ObstacleMapOptions::IsValid(std::string* error) const {
  using internal::Bad;
  std::string e;
  if (!std::isfinite(resolution) || resolution <= 0) {
    e = Bad("resolution", resolution, "finite and > 0");
  } else if (!std::isfinite(max_range) || max_range <= 0) {
    e = Bad("max_range", max_range, "finite and > 0");
  } else if (!std::isfinite(shadow_depth) || shadow_depth < 0) {
    e = Bad("shadow_depth", shadow_depth, "finite and >= 0");
  } else if (roi_C &&
             (!roi_C->min().allFinite() || !roi_C->max().allFinite() || roi_C->isEmpty())) {
    std::ostringstream os;
    os << "ObstacleMapOptions: roi_C must be finite and not empty; got min ["
       << roi_C->min().transpose() << "] max [" << roi_C->max().transpose() << "]";
    e = os.str();
  }
  if (e.empty()) return true;
  if (error != nullptr) *error = e;
  return false;
}

ObstacleMapResult BuildObstacleMap(const PointCloud& scene_C, const std::vector<PointLabel>& labels,
                                   const ObstacleMapOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (!labels.empty() && labels.size() != scene_C.size()) {
    throw std::invalid_argument("BuildObstacleMap: labels must be empty or one per point; got " +
                                std::to_string(labels.size()) + " labels for " +
                                std::to_string(scene_C.size()) + " points");
  }
  ObstacleMapResult r{ObstacleMap(options.resolution), {}, 0, 0, 0, 0, 0, 0, {}};
  octomap::OcTree& tree = ObstacleMapBuilder::Tree(r.map);

  // One ray per point; an end voxel is occupied when it holds an obstacle or support point.
  struct End {
    Eigen::Vector3d p;
    bool obstacle = false, support = false, target = false;
  };
  std::unordered_map<octomap::OcTreeKey, End, octomap::OcTreeKey::KeyHash> ends;
  std::vector<octomap::OcTreeKey> order;  // first-seen order, for determinism
  const octomap::point3d origin(0, 0, 0);
  // Each ray's end (clipped to max_range), or nothing for a point at the origin or off the tree.
  std::vector<std::optional<octomap::point3d>> ray_end(scene_C.size());
  octomap::OcTreeKey lo, hi;
  if (!tree.coordToKeyChecked(origin, lo)) throw std::logic_error("origin off the octree");
  hi = lo;
  for (size_t i = 0; i < scene_C.size(); ++i) {
    const PointLabel label = labels.empty() ? PointLabel::kObstacle : labels[i];
    r.target_points += label == PointLabel::kTarget;
    r.support_points += label == PointLabel::kSupport;
    const Eigen::Vector3d p = scene_C.points[i].cast<double>();
    const double range = p.norm();
    if (!(range > 0)) continue;
    const bool beyond = range > options.max_range;
    const octomap::point3d end = internal::ToOcto(beyond ? p * (options.max_range / range) : p);
    octomap::OcTreeKey key;
    if (!tree.coordToKeyChecked(end, key)) continue;
    ray_end[i] = end;
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], key[a]);
      hi[a] = std::max(hi[a], key[a]);
    }
    if (beyond) {
      ++r.beyond_range;
      continue;
    }
    auto [it, inserted] = ends.try_emplace(key);
    if (inserted) {
      it->second.p = p;
      order.push_back(key);
    }
    (label == PointLabel::kTarget    ? it->second.target
     : label == PointLabel::kSupport ? it->second.support
                                     : it->second.obstacle) = true;
  }
  internal::KeyMarks free_keys(lo, hi);
  octomap::KeyRay ray;
  for (const auto& end : ray_end) {
    if (!end) continue;
    ++r.rays;
    if (!tree.computeRayKeys(origin, *end, ray)) continue;
    for (const auto& k : ray) free_keys.Insert(k);
  }

  // Free first, then occupied (occupied wins); target-only end voxels stay unknown. Keys are
  // sorted so that the tree is built the same way every time.
  for (const auto& k : free_keys.Sorted()) {
    if (ends.find(k) == ends.end()) tree.updateNode(k, false, /*lazy_eval=*/true);
  }
  std::vector<octomap::OcTreeKey> occupied_sorted;
  for (const auto& key : order) {
    const End& e = ends.at(key);
    if (e.obstacle || e.support) occupied_sorted.push_back(key);
  }
  std::sort(occupied_sorted.begin(), occupied_sorted.end(), internal::KeyLess);
  for (const auto& k : occupied_sorted) tree.updateNode(k, true, /*lazy_eval=*/true);
  tree.updateInnerOccupancy();
  tree.toMaxLikelihood();
  tree.prune();

  std::vector<Eigen::Vector3d> centres;
  internal::OccupiedCentres(tree, options.roi_C, &centres);
  r.occupied_voxels = static_cast<int>(centres.size());

  // Shadows: unknown voxels behind obstacle points.
  if (options.unknown_occupied && options.shadow_depth > 0) {
    octomap::KeySet shadow;
    for (size_t i = 0; i < scene_C.size(); ++i) {
      if (!labels.empty() && labels[i] != PointLabel::kObstacle) continue;
      const Eigen::Vector3d start = scene_C.points[i].cast<double>();  // the hit
      const double range = start.norm();
      octomap::OcTreeKey key;
      if (!(range > 0) || range > options.max_range ||
          !tree.coordToKeyChecked(internal::ToOcto(start), key)) {
        continue;
      }
      const Eigen::Vector3d stop = start + (options.shadow_depth / range) * start;
      if (!tree.computeRayKeys(internal::ToOcto(start), internal::ToOcto(stop), ray)) continue;
      for (const auto& k : ray) {
        if (k == key) continue;
        const Eigen::Vector3d c = internal::FromOcto(tree.keyToCoord(k));
        if (options.roi_C && !options.roi_C->contains(c)) {
          // Leaving the ROI ends the shadow; not yet in it, keep going.
          if (options.roi_C->contains(start)) break;
          continue;
        }
        // The target or the support ends a shadow (their own shadows are not counted); other
        // obstacles' voxels and voxels some ray has seen free are passed over.
        auto hit = ends.find(k);
        if (hit != ends.end() && (hit->second.target || hit->second.support)) break;
        if (tree.search(k) == nullptr) shadow.insert(k);
      }
    }
    for (const auto& k : shadow) centres.push_back(internal::FromOcto(tree.keyToCoord(k)));
    r.shadow_voxels = static_cast<int>(shadow.size());
  }
  internal::SortCentres(&centres);
  r.voxels_C.resolution = tree.getResolution();
  r.voxels_C.centers_W = std::move(centres);

  std::ostringstream os;
  os << scene_C.size() << " points (" << r.target_points << " target, " << r.support_points
     << " support, " << r.beyond_range << " beyond " << options.max_range << " m) -> " << r.rays
     << " rays; octree of " << tree.getNumLeafNodes() << " leaves at " << tree.getResolution() * 1e3
     << " mm; exported " << r.occupied_voxels << " occupied + " << r.shadow_voxels
     << " shadow voxels" << (options.roi_C ? " in the ROI" : "");
  r.message = os.str();
  return r;
}

model::OccupiedVoxels LoadObstacleVoxels(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::runtime_error(path + ": no such file");
  }
  ObstacleMap map;
  octomap::OcTree& tree = ObstacleMapBuilder::Tree(map);
  if (!tree.readBinary(path)) {
    throw std::runtime_error(path + ": not an OctoMap binary octree (.bt)");
  }
  return map.OccupiedLeaves();
}

}  // namespace perception
