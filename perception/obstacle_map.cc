#include "perception/obstacle_map.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "model/atomic_file.h"
#include "model/input_limits.h"
#include "model/octree_fill.h"
#include "model/parallel_for.h"

namespace perception {

struct ObstacleMap::Impl {
  explicit Impl(double resolution) : tree(resolution) {}
  octomap::OcTree tree;
};

// Gives BuildObstacleMap and LoadObstacleVoxels the tree behind an ObstacleMap.
struct ObstacleMapBuilder {
  static octomap::OcTree& Tree(ObstacleMap& map) { return map.impl_->tree; }
  static const octomap::OcTree& Tree(const ObstacleMap& map) { return map.impl_->tree; }
  // A deep copy (octomap trees are copied by their copy constructor, never assigned).
  static ObstacleMap Copy(const ObstacleMap& map) {
    ObstacleMap out(map.resolution());
    out.impl_ = std::make_unique<ObstacleMap::Impl>(*map.impl_);
    return out;
  }
};

namespace internal {
namespace {

// Empty when `roi` is finite and not empty, else what is wrong with it, after `who`.
std::string RoiError(const std::string& who, const Eigen::AlignedBox3d& roi) {
  if (roi.min().allFinite() && roi.max().allFinite() && !roi.isEmpty()) return {};
  std::ostringstream os;
  os << who << ": roi_C must be finite and not empty; got min [" << roi.min().transpose()
     << "] max [" << roi.max().transpose() << "]";
  return os.str();
}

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
  // Small enough to be inlined in the shadows' loop, which asks four times per voxel; the hash
  // set's lookup out of line.
  bool Contains(const octomap::OcTreeKey& k) const {
    if (!dense_) return SparseContains(k);
    // Below lo_ wraps around to a large unsigned offset: one comparison per axis.
    const uint64_t x = static_cast<uint32_t>(k[0] - lo_[0]),
                   y = static_cast<uint32_t>(k[1] - lo_[1]),
                   z = static_cast<uint32_t>(k[2] - lo_[2]);
    if (x >= static_cast<uint64_t>(dims_[0]) || y >= static_cast<uint64_t>(dims_[1]) ||
        z >= static_cast<uint64_t>(dims_[2]))
      return false;
    const uint64_t v =
        x + static_cast<uint64_t>(dims_[0]) * (y + static_cast<uint64_t>(dims_[1]) * z);
    return (bits_[v >> 6] >> (v & 63)) & 1;
  }
  // Adds every key of `other`, a set over the same box.
  void Merge(const KeyMarks& other) {
    if (!dense_) {
      set_.insert(other.set_.begin(), other.set_.end());
      return;
    }
    for (size_t w = 0; w < bits_.size(); ++w) bits_[w] |= other.bits_[w];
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
  [[gnu::noinline]] bool SparseContains(const octomap::OcTreeKey& k) const {
    return set_.count(k) > 0;
  }
  int64_t Index(const octomap::OcTreeKey& k) const {
    return (k[0] - lo_[0]) + dims_[0] * ((k[1] - lo_[1]) + dims_[1] * (k[2] - lo_[2]));
  }
  octomap::OcTreeKey lo_;
  std::array<int64_t, 3> dims_{};
  bool dense_ = false;
  std::vector<uint64_t> bits_;
  octomap::KeySet set_;
};

// A key as one integer whose order is KeyLess's (z, y, x) order reversed to (x, y, z): the order
// of the keys' centres compared by x, then y, then z (a key's coordinate grows with it).
uint64_t Pack(const octomap::OcTreeKey& k) {
  return (uint64_t{k[0]} << 32) | (uint64_t{k[1]} << 16) | uint64_t{k[2]};
}
octomap::OcTreeKey Unpack(uint64_t v) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(v >> 32),
                            static_cast<octomap::key_type>((v >> 16) & 0xffff),
                            static_cast<octomap::key_type>(v & 0xffff));
}

// The keys whose centres (as keyToCoord gives them, in float) lie in a box: per axis an interval,
// since a key's coordinate does not decrease as the key grows.
class KeyBox {
 public:
  KeyBox(const octomap::OcTree& tree, const std::optional<Eigen::AlignedBox3d>& box) {
    if (!box) return;
    for (int a = 0; a < 3; ++a) {
      auto coord = [&](int k) {
        return static_cast<double>(
            static_cast<float>(tree.keyToCoord(static_cast<octomap::key_type>(k))));
      };
      // The first key at or above the minimum, and the first above the maximum.
      int lo = 0, hi = 65536;
      while (lo < hi) {
        const int mid = (lo + hi) / 2;
        coord(mid) >= box->min()[a] ? hi = mid : lo = mid + 1;
      }
      lo_[a] = lo;
      int lo2 = lo, hi2 = 65536;
      while (lo2 < hi2) {
        const int mid = (lo2 + hi2) / 2;
        coord(mid) > box->max()[a] ? hi2 = mid : lo2 = mid + 1;
      }
      hi_[a] = lo2 - 1;
    }
  }
  bool Contains(const octomap::OcTreeKey& k) const {
    return k[0] >= lo_[0] && k[0] <= hi_[0] && k[1] >= lo_[1] && k[1] <= hi_[1] && k[2] >= lo_[2] &&
           k[2] <= hi_[2];
  }
  // The box's corners as keys; a box with no key (an ROI between two voxels' centres) gives a
  // box of one key, never contained.
  octomap::OcTreeKey lo() const { return Key(lo_); }
  octomap::OcTreeKey hi() const {
    for (int a = 0; a < 3; ++a)
      if (hi_[a] < lo_[a]) return Key(lo_);
    return Key(hi_);
  }

 private:
  static octomap::OcTreeKey Key(const std::array<int, 3>& k) {
    auto c = [](int v) { return static_cast<octomap::key_type>(std::clamp(v, 0, 65535)); };
    return octomap::OcTreeKey(c(k[0]), c(k[1]), c(k[2]));
  }
  std::array<int, 3> lo_{0, 0, 0}, hi_{65535, 65535, 65535};
};

// The occupied leaves of `tree` as finest keys (Pack), in no order: each leaf's key with the low
// (max_depth - depth) bits free. Centres come from these keys, so a voxel has the same centre
// however the tree was pruned.
void OccupiedKeys(const octomap::OcTree& tree, std::vector<uint64_t>* out) {
  const unsigned max_depth = tree.getTreeDepth();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const octomap::OcTreeKey k0 = it.getIndexKey();
    const int n = 1 << (max_depth - it.getDepth());
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) {
          out->push_back(Pack(octomap::OcTreeKey(static_cast<octomap::key_type>(k0[0] + i),
                                                 static_cast<octomap::key_type>(k0[1] + j),
                                                 static_cast<octomap::key_type>(k0[2] + k))));
        }
  }
}

// The centres of `keys` (Pack), sorted by (x, y, z): the keys' packed order.
std::vector<Eigen::Vector3d> SortedCentres(const octomap::OcTree& tree,
                                           std::vector<uint64_t> keys) {
  std::sort(keys.begin(), keys.end());
  std::vector<Eigen::Vector3d> centres;
  centres.reserve(keys.size());
  for (uint64_t k : keys) centres.push_back(FromOcto(tree.keyToCoord(Unpack(k))));
  return centres;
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
  std::vector<uint64_t> keys;
  internal::OccupiedKeys(impl_->tree, &keys);
  v.centers_W = internal::SortedCentres(impl_->tree, std::move(keys));
  return v;
}

namespace {
// Debian's OctoMap announces the tree's type on std::cerr as it reads; that says nothing to a
// user, so std::cerr goes nowhere while `f` runs.
// One call at a time: the swap of std::cerr's buffer is process-wide (batch items run side by
// side).
template <typename F>
bool QuietOctomap(F f) {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  std::ostringstream announced;
  struct Restore {
    std::streambuf* buffer;
    ~Restore() { std::cerr.rdbuf(buffer); }
  } restore{std::cerr.rdbuf(announced.rdbuf())};
  return f();
}

// OctoMap's reader trusts the file: it reads past the end without noticing (and then keeps
// making children from the last byte it read, without a depth limit), so a truncated or
// hostile .bt asks for gigabytes. The header is read as OcTree::readBinary reads it and the node
// stream walked, without building anything, before OctoMap sees the file.
void CheckBtFile(const std::string& path) {
  model::CheckFileSize(path, model::kMaxOctreeFileBytes, "an octree file");
  std::ifstream s(path, std::ios::binary);
  const auto fail = [&](const std::string& what) {
    throw std::runtime_error(path + ": not an OctoMap binary octree (.bt): " + what);
  };
  std::string line;
  std::getline(s, line);
  if (line.rfind("# Octomap OcTree binary file", 0) != 0) fail("no '# Octomap OcTree binary file'");
  std::string id;
  long long size = -1;
  double res = 0;
  bool data = false;
  for (std::string token; !data && s >> token;) {
    if (token == "data") {
      data = true;
    } else if (token == "id") {
      s >> id;
    } else if (token == "res") {
      s >> res;
    } else if (token == "size") {
      s >> size;
    }
    if (token != "id" && token != "res" && token != "size") {
      // "data", a comment or an unknown keyword: OctoMap skips the rest of the line.
      s.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
    }
  }
  if (!data) fail("no 'data' line");
  if (id != "OcTree") fail("id '" + id + "', not OcTree");
  if (!std::isfinite(res) || res <= 0) fail("res must be finite and > 0");
  if (size < 0 || size > static_cast<long long>(UINT32_MAX)) fail("size out of range");
  if (size == 0) return;
  constexpr int kTreeDepth = 16;  // OcTree's fixed depth: leaves are at level 16
  if (s.tellg() < 0) fail("the node data ends early");
  // The node stream, read once (the file is at most kMaxOctreeFileBytes).
  const std::string bytes{std::istreambuf_iterator<char>(s), std::istreambuf_iterator<char>()};
  size_t at = 0;
  long long nodes = 1;
  // Each node is two bytes, two bits per child: 01 occupied leaf, 10 free leaf, 11 inner node
  // whose own two bytes follow (depth first, children in order).
  const std::function<void(int)> walk = [&](int depth) {
    if (at + 2 > bytes.size()) fail("the node data ends early");
    const unsigned bits = static_cast<unsigned char>(bytes[at]) |
                          static_cast<unsigned>(static_cast<unsigned char>(bytes[at + 1])) << 8;
    at += 2;
    for (int i = 0; i < 8; ++i) {
      const unsigned child = (bits >> (2 * i)) & 3u;
      if (child != 0) ++nodes;
      if (child == 3) {
        if (depth + 1 >= kTreeDepth) fail("a node below the tree's 16 levels");
        walk(depth + 1);
      }
    }
  };
  walk(0);
  if (nodes != size) {
    fail("the header's size is " + std::to_string(size) + ", the data holds " +
         std::to_string(nodes) + " nodes");
  }
}

}  // namespace

void ObstacleMap::WriteBt(const std::string& path) const {
  model::WriteFileAtomically(
      path,
      [&](std::ostream& out) {
        // OcTree::writeBinaryConst() with its header, without the " done." it prints on stderr.
        const octomap::OcTree& tree = impl_->tree;
        out << "# Octomap OcTree binary file\n# (feel free to add / change comments, but leave the "
               "first line as it is!)\n#\n"
            << "id " << tree.getTreeType() << "\nsize " << tree.size() << "\nres "
            << tree.getResolution() << "\ndata\n";
        tree.writeBinaryData(out);
        if (!out) throw std::runtime_error(path + ": OctoMap could not write the octree");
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
  } else if (roi_C) {
    e = internal::RoiError("ObstacleMapOptions", *roi_C);
  }
  if (e.empty() && !sensor_C.allFinite()) {
    e = "ObstacleMapOptions: sensor_C must be finite";
  }
  if (e.empty() && threads < 1) {
    e = "ObstacleMapOptions: threads must be >= 1; got " + std::to_string(threads);
  }
  if (e.empty()) return true;
  if (error != nullptr) *error = e;
  return false;
}

namespace internal {
// What one end voxel holds.
struct EndVoxel {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();  // of its points, for their mean
  int points = 0;
  bool obstacle = false, support = false;
  std::vector<int> objects;  // the objects with points in it, ascending
  bool Holds(int object) const {
    return std::binary_search(objects.begin(), objects.end(), object);
  }
};
}  // namespace internal

struct SceneObstacleMap::Impl {
  explicit Impl(const ObstacleMapOptions& o) : options(o), base(o.resolution) {}
  ObstacleMapOptions options;
  std::vector<Eigen::Vector3f> points_C;
  std::vector<int> owners;  // one per point (every point an obstacle when given empty)
  ObstacleMap base;         // free space, and obstacle and support end voxels occupied
  std::unordered_map<octomap::OcTreeKey, internal::EndVoxel, octomap::OcTreeKey::KeyHash> ends;
  // For the shadows: the voxels some ray crossed or ended in (known, or an object's), and the
  // support's end voxels; finest keys, so no tree search per step.
  std::unique_ptr<internal::KeyMarks> known, support_ends;
  // The keys (Pack) of base's occupied voxels (finest resolution), for every target's export.
  std::vector<uint64_t> occupied;
  int rays = 0, support_points = 0, beyond_range = 0;

  // The end voxels that are occupied in the map of `target` but not in base: those of the other
  // objects (without obstacle or support points, which base has occupied already), sorted.
  std::vector<octomap::OcTreeKey> OtherObjects(int target) const {
    std::vector<octomap::OcTreeKey> others;
    for (const auto& [key, e] : ends) {
      if (e.obstacle || e.support || e.objects.empty()) continue;
      if (target < 0 || (e.objects.size() == 1 && e.objects[0] == target)) continue;
      others.push_back(key);
    }
    std::sort(others.begin(), others.end(), internal::KeyLess);
    return others;
  }
};

SceneObstacleMap::SceneObstacleMap(const PointCloud& scene_C, std::vector<int> owners,
                                   const ObstacleMapOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (!owners.empty() && owners.size() != scene_C.size()) {
    throw std::invalid_argument("SceneObstacleMap: owners must be empty or one per point; got " +
                                std::to_string(owners.size()) + " owners for " +
                                std::to_string(scene_C.size()) + " points");
  }
  if (owners.empty()) owners.assign(scene_C.size(), -1);
  impl_ = std::make_unique<Impl>(options);
  Impl& m = *impl_;
  m.points_C = scene_C.points;
  m.owners = std::move(owners);
  octomap::OcTree& tree = ObstacleMapBuilder::Tree(m.base);

  // The end voxels, and the voxels the clipped rays of far points end in.
  const Eigen::Vector3d sensor = options.sensor_C;
  const octomap::point3d origin = internal::ToOcto(sensor);
  octomap::OcTreeKey lo, hi;
  if (!tree.coordToKeyChecked(origin, lo)) throw std::logic_error("origin off the octree");
  hi = lo;
  octomap::KeySet clipped;
  for (size_t i = 0; i < m.points_C.size(); ++i) {
    const int owner = m.owners[i];
    m.support_points += owner == kSupportOwner;
    const Eigen::Vector3d p = m.points_C[i].cast<double>();
    const double range = (p - sensor).norm();
    if (!(range > 0)) continue;
    const bool beyond = range > options.max_range;
    octomap::OcTreeKey key;
    if (!tree.coordToKeyChecked(
            internal::ToOcto(beyond ? sensor + (p - sensor) * (options.max_range / range) : p),
            key)) {
      continue;
    }
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], key[a]);
      hi[a] = std::max(hi[a], key[a]);
    }
    if (beyond) {
      ++m.beyond_range;
      clipped.insert(key);
      continue;
    }
    internal::EndVoxel& e = m.ends[key];
    e.sum += p;
    ++e.points;
    if (owner >= 0) {
      if (!e.Holds(owner))
        e.objects.insert(std::upper_bound(e.objects.begin(), e.objects.end(), owner), owner);
    } else {
      (owner == kSupportOwner ? e.support : e.obstacle) = true;
    }
  }

  // One ray per end voxel, to the mean of its points (on the surface they sample: a ray to the
  // voxel's centre would clear voxels inside the solid), or to the centre of a clipped ray's
  // voxel. Keys are sorted so that the tree is built the same way every time.
  std::vector<octomap::OcTreeKey> targets;
  targets.reserve(m.ends.size() + clipped.size());
  for (const auto& [key, e] : m.ends) targets.push_back(key);
  for (const auto& key : clipped) {
    if (m.ends.find(key) == m.ends.end()) targets.push_back(key);
  }
  std::sort(targets.begin(), targets.end(), internal::KeyLess);
  m.rays = static_cast<int>(targets.size());
  internal::KeyMarks end_keys(lo, hi);
  m.support_ends = std::make_unique<internal::KeyMarks>(lo, hi);
  for (const auto& [key, e] : m.ends) {
    end_keys.Insert(key);
    if (e.support) m.support_ends->Insert(key);
  }
  // The rays' keys on `threads` threads, each into its own set over the same box (a set union:
  // the same for any count).
  const int chunks = std::max(1, std::min<int>(options.threads, static_cast<int>(targets.size())));
  std::vector<internal::KeyMarks> chunk_free(chunks, internal::KeyMarks(lo, hi));
  model::ParallelFor(chunks, chunks, [&](int c) {
    octomap::KeyRay ray;
    const size_t begin = targets.size() * c / chunks, end = targets.size() * (c + 1) / chunks;
    for (size_t i = begin; i < end; ++i) {
      const auto& key = targets[i];
      auto e = m.ends.find(key);
      const octomap::point3d to = e != m.ends.end()
                                      ? internal::ToOcto(e->second.sum / e->second.points)
                                      : tree.keyToCoord(key);
      if (!tree.computeRayKeys(origin, to, ray)) continue;
      for (const auto& k : ray) chunk_free[c].Insert(k);
    }
  });
  internal::KeyMarks free_keys = std::move(chunk_free[0]);
  for (int c = 1; c < chunks; ++c) free_keys.Merge(chunk_free[c]);
  chunk_free.clear();
  // Free voxels and the obstacles' and support's end voxels, one update each (what
  // tree.updateNode(key, occupied, lazy) gives, in one depth-first pass); end voxels are never
  // free (objects' stay unknown).
  std::vector<std::pair<octomap::OcTreeKey, float>> leaves;
  for (const auto& k : free_keys.Sorted()) {
    if (!end_keys.Contains(k)) leaves.emplace_back(k, tree.getProbMissLog());
  }
  for (const auto& key : targets) {
    auto it = m.ends.find(key);
    if (it != m.ends.end() && (it->second.obstacle || it->second.support))
      leaves.emplace_back(key, tree.getProbHitLog());
  }
  // Then inner occupancy, maximum likelihood and pruning, in the same pass.
  model::FillEmptyTree(&tree, std::move(leaves), /*once_each=*/false,
                       model::FillFinish::kMaxLikelihoodPruned);
  free_keys.Merge(end_keys);
  m.known = std::make_unique<internal::KeyMarks>(std::move(free_keys));
  internal::OccupiedKeys(tree, &m.occupied);
}

SceneObstacleMap::~SceneObstacleMap() = default;
SceneObstacleMap::SceneObstacleMap(SceneObstacleMap&&) noexcept = default;
SceneObstacleMap& SceneObstacleMap::operator=(SceneObstacleMap&&) noexcept = default;

ObstacleMap SceneObstacleMap::MapFor(int target) const {
  const Impl& m = *impl_;
  ObstacleMap map = ObstacleMapBuilder::Copy(m.base);
  // The other objects' end voxels become occupied.
  const std::vector<octomap::OcTreeKey> others = m.OtherObjects(target);
  if (others.empty()) return map;
  octomap::OcTree& tree = ObstacleMapBuilder::Tree(map);
  for (const auto& k : others) tree.updateNode(k, true, /*lazy_eval=*/true);
  tree.updateInnerOccupancy();
  tree.toMaxLikelihood();
  tree.prune();
  return map;
}

ObstacleMapResult SceneObstacleMap::For(int target, const std::optional<Eigen::AlignedBox3d>& roi_C,
                                        bool with_map) const {
  const Impl& m = *impl_;
  const ObstacleMapOptions& options = m.options;
  if (roi_C) {
    const std::string e = internal::RoiError("SceneObstacleMap::For", *roi_C);
    if (!e.empty()) throw std::invalid_argument(e);
  }
  ObstacleMapResult r{with_map ? MapFor(target) : ObstacleMap(options.resolution),
                      {},
                      m.rays,
                      0,
                      m.support_points,
                      m.beyond_range,
                      0,
                      0,
                      {}};
  // Keys and coordinates: the scene's tree (the target's has the same geometry).
  const octomap::OcTree& tree = ObstacleMapBuilder::Tree(m.base);
  for (int owner : m.owners) r.target_points += target >= 0 && owner == target;

  // The target map's occupied voxels: the scene's, and the other objects' end voxels (what
  // MapFor(target) has occupied, without building it). Keys (Pack) until the end: they sort as
  // their centres do, and faster.
  const internal::KeyBox in_roi(tree, roi_C);
  std::vector<uint64_t> keys;
  for (uint64_t k : m.occupied) {
    if (in_roi.Contains(internal::Unpack(k))) keys.push_back(k);
  }
  for (const auto& k : m.OtherObjects(target)) {
    if (in_roi.Contains(k)) keys.push_back(internal::Pack(k));
  }
  r.occupied_voxels = static_cast<int>(keys.size());

  // Shadows: unknown voxels behind obstacle points (obstacles, and other objects for a target).
  if (options.unknown_occupied && options.shadow_depth > 0) {
    // The end voxels of the target (of every object for none), and the shadows found, in the
    // ROI (only voxels in it are looked up): bitmaps over its box of keys.
    internal::KeyMarks target_keys(in_roi.lo(), in_roi.hi()), shadow_keys(in_roi.lo(), in_roi.hi());
    for (const auto& [key, e] : m.ends) {
      if (in_roi.Contains(key) && (target < 0 ? !e.objects.empty() : e.Holds(target)))
        target_keys.Insert(key);
    }
    const double reach2 = options.shadow_depth * options.shadow_depth;
    std::vector<uint64_t> shadow;  // each once
    octomap::KeyRay ray;
    for (size_t i = 0; i < m.points_C.size(); ++i) {
      const int owner = m.owners[i];
      if (owner == kSupportOwner || (owner >= 0 && (target < 0 || owner == target))) continue;
      const Eigen::Vector3d start = m.points_C[i].cast<double>();  // the hit
      // A shadow cannot reach an ROI farther than shadow_depth.
      if (roi_C && roi_C->squaredExteriorDistance(start) > reach2) continue;
      const Eigen::Vector3d ray_C = start - options.sensor_C;
      const double range = ray_C.norm();
      octomap::OcTreeKey key;
      if (!(range > 0) || range > options.max_range ||
          !tree.coordToKeyChecked(internal::ToOcto(start), key)) {
        continue;
      }
      const Eigen::Vector3d stop = start + (options.shadow_depth / range) * ray_C;
      if (!tree.computeRayKeys(internal::ToOcto(start), internal::ToOcto(stop), ray)) continue;
      const bool starts_in_roi = !roi_C || roi_C->contains(start);
      for (const auto& k : ray) {
        if (k == key) continue;
        if (!in_roi.Contains(k)) {
          // Leaving the ROI ends the shadow; not yet in it, keep going.
          if (starts_in_roi) break;
          continue;
        }
        // The target or the support ends a shadow (their own shadows are not counted); other
        // obstacles' voxels (other objects' too, occupied in this map) and voxels some ray has
        // seen free are passed over.
        if (m.support_ends->Contains(k) || target_keys.Contains(k)) break;
        if (!m.known->Contains(k) && !shadow_keys.Contains(k)) {
          shadow_keys.Insert(k);
          shadow.push_back(internal::Pack(k));
        }
      }
    }
    std::sort(shadow.begin(), shadow.end());
    keys.insert(keys.end(), shadow.begin(), shadow.end());
    r.shadow_voxels = static_cast<int>(shadow.size());
  }
  r.voxels_C.resolution = tree.getResolution();
  r.voxels_C.centers_W = internal::SortedCentres(tree, std::move(keys));

  std::ostringstream os;
  os << m.points_C.size() << " points (" << r.target_points << " target, " << r.support_points
     << " support, " << r.beyond_range << " beyond " << options.max_range << " m) -> " << r.rays
     << " rays; scene octree of " << tree.getNumLeafNodes() << " leaves at "
     << tree.getResolution() * 1e3 << " mm; exported " << r.occupied_voxels << " occupied + "
     << r.shadow_voxels << " shadow voxels" << (roi_C ? " in the ROI" : "");
  r.message = os.str();
  return r;
}

ObstacleMapResult BuildObstacleMap(const PointCloud& scene_C, const std::vector<PointLabel>& labels,
                                   const ObstacleMapOptions& options) {
  // The count in the caller's terms; the scene map checks the options.
  if (!labels.empty() && labels.size() != scene_C.size()) {
    throw std::invalid_argument("BuildObstacleMap: labels must be empty or one per point; got " +
                                std::to_string(labels.size()) + " labels for " +
                                std::to_string(scene_C.size()) + " points");
  }
  std::vector<int> owners(labels.size(), -1);
  for (size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] == PointLabel::kTarget) owners[i] = 0;
    if (labels[i] == PointLabel::kSupport) owners[i] = kSupportOwner;
  }
  return SceneObstacleMap(scene_C, std::move(owners), options).For(0, options.roi_C);
}

model::OccupiedVoxels LoadObstacleVoxels(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::runtime_error(path + ": no such file");
  }
  CheckBtFile(path);
  ObstacleMap map;
  octomap::OcTree& tree = ObstacleMapBuilder::Tree(map);
  if (!QuietOctomap([&] { return tree.readBinary(path); })) {
    throw std::runtime_error(path + ": not an OctoMap binary octree (.bt)");
  }
  // A leaf high in the tree stands for 8^(16 - depth) voxels of the finest level, each listed.
  constexpr double kMaxVoxels = 1 << 22;  // a plan's map has ~10^5; listing 2^22 takes a second
  double voxels = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (tree.isNodeOccupied(*it)) voxels += std::pow(8.0, tree.getTreeDepth() - it.getDepth());
  }
  if (voxels > kMaxVoxels) {
    throw std::runtime_error(path + ": the octree's occupied leaves hold " +
                             std::to_string(static_cast<long long>(voxels)) +
                             " voxels of its resolution, more than the " +
                             std::to_string(static_cast<long long>(kMaxVoxels)) +
                             " an obstacle map may have");
  }
  return map.OccupiedLeaves();
}

}  // namespace perception
