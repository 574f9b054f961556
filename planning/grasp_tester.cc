#include "planning/grasp_tester.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBB.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "model/octree_fill.h"
#include "model/parallel_for.h"
#include "planning/fcl_mesh.h"
#include "planning/friction.h"

namespace planning {

using Bvh = fcl::BVHModel<fcl::OBBRSSd>;
// For primitive-versus-mesh collision tests. FCL fits the primitive's bounding volume in the
// mesh's BV type on every call: for OBB that is exact and cheap for boxes, cylinders and spheres,
// for OBBRSS an eigen-decomposition of the primitive's vertices that costs more than the test.
using ObbBvh = fcl::BVHModel<fcl::OBBd>;

namespace internal {
namespace {

// The FCL shape of a hand link's piece, with its local bounds (aabb_local) computed.
std::shared_ptr<fcl::CollisionGeometryd> MakeShape(const model::Shape& shape) {
  std::shared_ptr<fcl::CollisionGeometryd> g;
  if (const auto* b = std::get_if<model::Box>(&shape)) g = std::make_shared<fcl::Boxd>(b->size());
  if (const auto* c = std::get_if<model::Cylinder>(&shape)) {
    g = std::make_shared<fcl::Cylinderd>(c->radius(), c->height());
  }
  if (const auto* s = std::get_if<model::Sphere>(&shape)) {
    g = std::make_shared<fcl::Sphered>(s->radius());
  }
  if (!g) {
    throw std::invalid_argument("GraspTester: no FCL primitive for a hand link's " +
                                model::ToString(shape));
  }
  g->computeLocalAABB();
  return g;
}

// How far above the touch distance the contact distance queries start (m). FCL's distance search
// keeps the nearest pair found so far (from a pair of first triangles, then depth first, nearer
// bounding volumes first) and skips a pair of volumes whose distance bound is no smaller than it.
// Started at touch_distance + this margin in place of infinity, it visits the same pairs in the
// same order but for volumes that cannot hold a pair nearer than that bound, so whenever the
// nearest pair is within the touch distance it finds that very pair (and its points) first; when
// it is not, both answers exceed the touch distance and the link is skipped alike. The margin
// covers any shortfall of the volumes' distance bounds (their rounding, about 1e-16 m) many
// times over.
constexpr double kDistanceBoundMargin = 1e-4;

// How much larger than the touch ball the ball of a contact's vertex probe is when it is tested
// against the object tree's boxes before FCL is asked (m): far more than those tests' rounding.
constexpr double kBallMargin = 1e-5;

// Distance of the part of `p` orthogonal to the unit axis through the origin.
double RadialDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& axis) {
  return (p - p.dot(axis) * axis).norm();
}

// What a link collides with at one configuration. The tester uses only `any()` and whether an
// obstacle blocks without the object (`obstacle && !object`), so once the object is hit the
// obstacles are not asked (`obstacle` then stays false).
struct Hit {
  bool object = false;
  bool obstacle = false;
  bool any() const { return object || obstacle; }
};

bool SameMesh(const model::TriangleMesh& a, const model::TriangleMesh& b) {
  return a.vertices == b.vertices && a.triangles == b.triangles;
}

}  // namespace

// Which of a scene's obstacles a run treats as left out (ObstaclesLeftOut), and whether one of
// the run's collision answers rested on them. Per Test call.
struct Trace {
  const std::vector<char>* left_out = nullptr;  // per Impl::obstacles entry; null: none
  bool voxels_left_out = false;
  bool relied = false;
};

}  // namespace internal

std::optional<ObstaclesLeftOut> LeftOut(const GraspScene& scene, const GraspScene& smaller) {
  if (!internal::SameMesh(scene.object_W, smaller.object_W) ||
      scene.object_material != smaller.object_material || scene.center_W != smaller.center_W ||
      scene.torque_scale != smaller.torque_scale || scene.up_W != smaller.up_W ||
      scene.arm != smaller.arm) {
    return std::nullopt;
  }
  ObstaclesLeftOut out;
  const auto& a = scene.obstacle_voxels_W;
  const auto& b = smaller.obstacle_voxels_W;
  if (b.empty()) {
    out.voxels = !a.empty();
  } else if (a.resolution != b.resolution || a.centers_W != b.centers_W) {
    return std::nullopt;
  }
  // smaller's obstacles, in order, matched to the first equal mesh of scene's not yet matched.
  out.meshes.assign(scene.obstacles_W.size(), true);
  size_t i = 0;
  for (const auto& m : smaller.obstacles_W) {
    while (i < scene.obstacles_W.size() && !internal::SameMesh(scene.obstacles_W[i], m)) ++i;
    if (i == scene.obstacles_W.size()) return std::nullopt;
    out.meshes[i++] = false;
  }
  return out;
}

class VoxelObstacles {
 public:
  std::shared_ptr<fcl::OcTreed> tree;  // null for no voxels
  size_t count = 0;
  double resolution = 0;

  // False when no voxel overlaps `box_W` (then nothing in it can collide with them); true when
  // one may. A summed-volume table of the voxels' cells answers in eight lookups, where FCL's
  // octree query descends the tree and tests shapes at its leaves.
  bool MayOverlap(const Eigen::AlignedBox3d& box_W) const {
    if (!tree) return false;
    if (table_.empty()) return true;  // too large a grid for a table: ask FCL
    Eigen::Vector3i lo, hi;
    for (int a = 0; a < 3; ++a) {
      lo[a] = static_cast<int>(std::floor((box_W.min()[a] - origin_[a]) / resolution));
      hi[a] = static_cast<int>(std::floor((box_W.max()[a] - origin_[a]) / resolution));
      lo[a] = std::max(lo[a], 0);
      hi[a] = std::min(hi[a], dims_[a] - 1);
      if (lo[a] > hi[a]) return false;
    }
    auto at = [&](int x, int y, int z) {  // cells with indices < (x, y, z)
      return table_[(static_cast<size_t>(z) * (dims_.y() + 1) + y) * (dims_.x() + 1) + x];
    };
    const int x0 = lo.x(), y0 = lo.y(), z0 = lo.z(), x1 = hi.x() + 1, y1 = hi.y() + 1,
              z1 = hi.z() + 1;
    const int64_t n = at(x1, y1, z1) - at(x0, y1, z1) - at(x1, y0, z1) - at(x1, y1, z0) +
                      at(x0, y0, z1) + at(x0, y1, z0) + at(x1, y0, z0) - at(x0, y0, z0);
    return n > 0;
  }

  // The table over the cells of `centres_W` (on a lattice of `resolution`).
  void BuildTable(const std::vector<Eigen::Vector3d>& centres_W) {
    Eigen::AlignedBox3d bounds;
    for (const auto& c : centres_W) bounds.extend(c);
    origin_ = bounds.min() - Eigen::Vector3d::Constant(0.5 * resolution);
    const Eigen::Vector3d cells = (bounds.sizes() / resolution).array().round() + 1;
    if (cells.prod() > kMaxTableCells) return;
    dims_ = cells.cast<int>();
    const size_t sx = dims_.x() + 1, sy = dims_.y() + 1, sz = dims_.z() + 1;
    table_.assign(sx * sy * sz, 0);
    for (const auto& c : centres_W) {
      const Eigen::Vector3i i = ((c - origin_) / resolution).array().floor().cast<int>();
      ++table_[((static_cast<size_t>(i.z()) + 1) * sy + i.y() + 1) * sx + i.x() + 1];
    }
    for (size_t z = 1; z < sz; ++z)  // prefix sums along x, then y, then z
      for (size_t y = 1; y < sy; ++y)
        for (size_t x = 1; x < sx; ++x)
          table_[(z * sy + y) * sx + x] += table_[(z * sy + y) * sx + x - 1];
    for (size_t z = 1; z < sz; ++z)
      for (size_t y = 1; y < sy; ++y)
        for (size_t x = 1; x < sx; ++x)
          table_[(z * sy + y) * sx + x] += table_[(z * sy + y - 1) * sx + x];
    for (size_t z = 1; z < sz; ++z)
      for (size_t y = 1; y < sy; ++y)
        for (size_t x = 1; x < sx; ++x)
          table_[(z * sy + y) * sx + x] += table_[((z - 1) * sy + y) * sx + x];
  }

 private:
  static constexpr double kMaxTableCells = 3.2e7;  // 128 MB of counts
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  std::vector<int32_t> table_;  // (dims + 1)^3 counts of the cells below each corner
};

class CollisionMesh {
 public:
  std::shared_ptr<ObbBvh> tree;        // for collision tests
  std::shared_ptr<Bvh> distance_tree;  // for the contacts' distances; null unless asked for
  size_t vertices = 0, triangles = 0;
};

std::shared_ptr<const CollisionMesh> BuildCollisionMesh(const model::TriangleMesh& mesh_W,
                                                        bool distances) {
  if (mesh_W.triangles.empty()) return nullptr;
  mesh_W.Validate("BuildCollisionMesh mesh");
  auto out = std::make_shared<CollisionMesh>();
  if (distances) {
    MeshBvhs both = MeshBvhPair(mesh_W);
    out->tree = std::move(both.obb);
    out->distance_tree = std::move(both.obbrss);
  } else {
    out->tree = MeshBvh<fcl::OBBd>(mesh_W);
  }
  out->vertices = mesh_W.vertices.size();
  out->triangles = mesh_W.triangles.size();
  return out;
}

std::shared_ptr<const VoxelObstacles> BuildVoxelObstacles(const model::OccupiedVoxels& voxels_W) {
  auto out = std::make_shared<VoxelObstacles>();
  out->count = voxels_W.centers_W.size();
  out->resolution = voxels_W.resolution;
  if (voxels_W.empty()) return out;
  const double res = voxels_W.resolution;
  if (!(res > 0) || !std::isfinite(res)) {
    throw std::invalid_argument(
        "GraspTester: obstacle_voxels_W.resolution must be finite and > 0; got " +
        std::to_string(res));
  }
  auto tree = std::make_shared<octomap::OcTree>(res);
  // One occupied leaf per voxel (a centre off the tree's range is dropped, as updateNode drops
  // it; a repeated one counts once), in one depth-first pass; the inner nodes once at the end.
  std::vector<std::pair<octomap::OcTreeKey, float>> leaves;
  leaves.reserve(voxels_W.centers_W.size());
  for (const auto& c : voxels_W.centers_W) {
    if (!c.allFinite()) throw std::invalid_argument("GraspTester: a non-finite obstacle voxel");
    octomap::OcTreeKey key;
    if (tree->coordToKeyChecked(
            octomap::point3d(static_cast<float>(c.x()), static_cast<float>(c.y()),
                             static_cast<float>(c.z())),
            key)) {
      leaves.emplace_back(key, tree->getProbHitLog());
    }
  }
  model::FillEmptyTree(tree.get(), std::move(leaves), /*once_each=*/true);
  tree->updateInnerOccupancy();
  out->tree = std::make_shared<fcl::OcTreed>(std::shared_ptr<const octomap::OcTree>(tree));
  out->BuildTable(voxels_W.centers_W);
  return out;
}

bool MayOverlap(const VoxelObstacles& voxels, const Eigen::AlignedBox3d& box_W) {
  return voxels.MayOverlap(box_W);
}

bool TesterOptions::IsValid(std::string* error) const {
  std::ostringstream os;
  if (!(contact_tolerance > 0) || !std::isfinite(contact_tolerance)) {
    os << "contact_tolerance must be finite and > 0; got " << contact_tolerance;
  } else if (!(touch_distance >= contact_tolerance) || !std::isfinite(touch_distance)) {
    os << "touch_distance must be finite and >= contact_tolerance; got " << touch_distance;
  } else if (!(max_travel > 0) || !std::isfinite(max_travel)) {
    os << "max_travel must be finite and > 0; got " << max_travel;
  } else if (!(backoff_step > 0) || !std::isfinite(backoff_step)) {
    os << "backoff_step must be finite and > 0; got " << backoff_step;
  } else if (max_backoffs < 0) {
    os << "max_backoffs must be >= 0; got " << max_backoffs;
  } else if (!(max_step > contact_tolerance) || !std::isfinite(max_step)) {
    os << "max_step must be finite and > contact_tolerance; got " << max_step;
  } else if (friction_edges < 3) {
    os << "friction_edges must be >= 3; got " << friction_edges;
  } else if (threads < 1) {
    os << "threads must be >= 1; got " << threads;
  }
  if (error) *error = os.str();
  return os.str().empty();
}

std::string OutcomeName(Outcome outcome) {
  switch (outcome) {
    case Outcome::kEvaluated:
      return "evaluated";
    case Outcome::kCollisionAtStart:
      return "collision_at_start";
    case Outcome::kNoContact:
      return "no_contact";
    case Outcome::kBlocked:
      return "blocked";
    case Outcome::kUnreachable:
      return "unreachable";
  }
  return "unknown";
}

struct GraspTester::Impl {
  struct FingerInfo {
    int proximal_joint, distal_joint, proximal_link, distal_link;
    double ratio;
    double r_proximal;              // proximal link's reach from its axis
    double r_distal;                // distal link's reach from its axis
    double r_distal_from_proximal;  // bound on the distal link's reach from the proximal axis
    // The joints from the proximal joint's parent link (chain_base) down to the distal link, in
    // order; empty when the distal link does not hang from the proximal joint.
    std::vector<int> chain;
    int chain_base = -1;
    // A parallel jaw's one-joint prismatic finger: the links its joint carries (its own and, by
    // fixed joints, its pad's). It closes toward its lower limit; the revolute fields are unused.
    bool jaw = false;
    std::vector<int> jaw_links;
  };
  std::vector<std::shared_ptr<Bvh>> links;  // per link; null where a link has no geometry
  std::shared_ptr<Bvh> object;              // for distances
  std::shared_ptr<ObbBvh> object_obb;       // for collision tests
  // Per link: its URDF primitives as FCL shapes with their poses X_LG.
  std::vector<std::vector<std::pair<std::shared_ptr<fcl::CollisionGeometryd>, Eigen::Isometry3d>>>
      link_shapes;
  std::vector<Eigen::AlignedBox3d> link_boxes_L;  // each link's bounds in its own frame
  std::vector<std::shared_ptr<ObbBvh>> obstacles;
  std::vector<int> obstacle_index;  // per obstacles entry: its index in the scene's obstacles_W
  std::shared_ptr<const VoxelObstacles> voxels;  // null when the scene has no obstacle voxels
  std::vector<FingerInfo> fingers;
  std::vector<double> link_friction;  // μ of each link on the object
  bool shortcuts = true;              // TesterOptions::shortcuts

  // The world bounds of link's primitive pieces at X_WL (from their FCL local bounds), grown by
  // 1 mm.
  Eigen::AlignedBox3d PiecesBox(int link, const Eigen::Isometry3d& X_WL) const {
    Eigen::AlignedBox3d box;
    for (const auto& [shape, X_LG] : link_shapes[link]) {
      const Eigen::Isometry3d X_WG = X_WL * X_LG;
      const fcl::AABBd& local = shape->aabb_local;
      const Eigen::Vector3d c = X_WG * local.center();
      const Eigen::Vector3d r = X_WG.linear().cwiseAbs() * (0.5 * (local.max_ - local.min_));
      box.extend(c - r);
      box.extend(c + r);
    }
    box.min() -= Eigen::Vector3d::Constant(1e-3);
    box.max() += Eigen::Vector3d::Constant(1e-3);
    return box;
  }

  // Whether the link's pieces at X_WL (bounded by `box`, PiecesBox) collide with the mesh. A
  // mesh whose bounds miss `box` (meshes are in W), or (with shortcuts) whose tree's root box is
  // 1 mm or more from a piece's box, cannot collide with it: FCL is not asked (most obstacles are
  // far from most links, and the table's bounds, tilted in the sensor frame, hold most of its
  // scene).
  bool MeshCollides(int link, const Eigen::Isometry3d& X_WL, const Eigen::AlignedBox3d& box,
                    const ObbBvh& mesh) const {
    if (!box.intersects(Eigen::AlignedBox3d(mesh.aabb_local.min_, mesh.aabb_local.max_))) {
      return false;
    }
    const fcl::OBBd& root = mesh.getBV(0).bv;
    for (const auto& [shape, X_LG] : link_shapes[link]) {
      const Eigen::Isometry3d X_WG = X_WL * X_LG;
      if (shortcuts) {
        // The piece's box grown by 1 mm against the root box: first its bounding ball along the
        // root box's axes, then the box itself with FCL's own test (which pads the boxes'
        // projections, so "disjoint" holds for the boxes themselves).
        const fcl::AABBd& local = shape->aabb_local;
        const Eigen::Vector3d half =
            0.5 * (local.max_ - local.min_) + Eigen::Vector3d::Constant(1e-3);
        const Eigen::Vector3d c_W = X_WG * local.center();
        const Eigen::Vector3d d = root.axis.transpose() * (c_W - root.To);
        if ((d.cwiseAbs() - root.extent).maxCoeff() > half.norm()) continue;
        if (!fcl::OBBd(X_WG.linear(), c_W, half).overlap(root)) continue;
      }
      if (Collides(*shape, X_WG, mesh)) return true;
    }
    return false;
  }

  bool VoxelsCollide(int link, const Eigen::Isometry3d& X_WL,
                     const Eigen::AlignedBox3d& box) const {
    if (!voxels || !voxels->MayOverlap(box)) return false;
    for (const auto& [shape, X_LG] : link_shapes[link]) {
      if (Collides(*shape, X_WL * X_LG, *voxels->tree)) return true;
    }
    return false;
  }

  // One primitive against a mesh or the voxels: near a face this is about 100 times faster than
  // FCL's mesh-versus-mesh test (0.3 µs against 30-60 µs).
  static bool Collides(const fcl::CollisionGeometryd& shape, const Eigen::Isometry3d& X_WG,
                       const fcl::CollisionGeometryd& other) {
    fcl::CollisionResultd result;
    fcl::collide(&shape, X_WG, &other, Eigen::Isometry3d::Identity(), fcl::CollisionRequestd(),
                 result);
    return result.isCollision();
  }

  // False when the ball of radius r about p_W misses the boxes of the object's OBB tree down to
  // its leaves, so no triangle of the object comes within r of p_W and FCL's collision test of a
  // smaller ball there says "no collision"; true when a leaf's box may hold one (then FCL is
  // asked). The nodes' boxes hold their triangles (FCL fits them to the vertices' projections).
  bool BallMayTouch(const Eigen::Vector3d& p_W, double r) const {
    const double r2 = r * r;
    int stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const auto& node = object_obb->getBV(stack[--top]);
      const fcl::OBBd& b = node.bv;
      const Eigen::Vector3d d = b.axis.transpose() * (p_W - b.To);
      if ((d.cwiseAbs() - b.extent).cwiseMax(0.0).squaredNorm() > r2) continue;
      if (node.isLeaf() || top + 2 > 128) return true;
      stack[top++] = node.rightChild();
      stack[top++] = node.leftChild();
    }
    return false;
  }

  // Whether the link at X_WL collides with the obstacles kept (`kept`) or with those `trace`
  // leaves out (!kept); without a trace every obstacle is kept.
  bool ObstaclesCollide(int link, const Eigen::Isometry3d& X_WL, const Eigen::AlignedBox3d& box,
                        const internal::Trace* trace, bool kept) const {
    const bool any_left_out = trace && (trace->left_out || trace->voxels_left_out);
    if (!kept && !any_left_out) return false;
    for (size_t i = 0; i < obstacles.size(); ++i) {
      const bool out = trace && trace->left_out && (*trace->left_out)[i];
      if (out != !kept) continue;
      if (MeshCollides(link, X_WL, box, *obstacles[i])) return true;
    }
    const bool voxels_out = trace && trace->voxels_left_out;
    return voxels_out == !kept && VoxelsCollide(link, X_WL, box);
  }

  // One link's collision answers at one pose X_WL, remembered for the run (with shortcuts): a
  // query asked again at the very same pose (bit for bit) is not asked of FCL again. While a
  // finger closes alone after breakaway its proximal link does not move, and the contacts of a
  // phase are found at the pose its last colliding check tested. Each answer is a function of
  // the link, its pose and the run's obstacles left out only, so it is the answer FCL would give.
  struct LinkMemo {
    bool set = false;
    Eigen::Isometry3d X_WL;
    Eigen::AlignedBox3d box;                  // PiecesBox(link, X_WL)
    signed char object = -1, kept = -1, out = -1;  // -1: not asked yet, else the answer
  };

  // One link at one pose: its answers, asked of FCL only once each when a memo is given.
  class LinkQuery {
   public:
    LinkQuery(const Impl& im, int link, const Eigen::Isometry3d& X_WL, std::vector<LinkMemo>* memo)
        : im_(im), link_(link), X_WL_(X_WL) {
      if (memo) {
        LinkMemo& e = (*memo)[link];
        if (!e.set || std::memcmp(e.X_WL.data(), X_WL.data(), sizeof(double) * 16) != 0) {
          e.set = true;
          e.X_WL = X_WL;
          e.box = im.PiecesBox(link, X_WL);
          e.object = e.kept = e.out = -1;
        }
        memo_ = &e;
        box_ = e.box;
      } else {
        box_ = im.PiecesBox(link, X_WL);
      }
    }
    bool Object() {
      return Ask(memo_ ? &memo_->object : nullptr,
                 [&] { return im_.MeshCollides(link_, X_WL_, box_, *im_.object_obb); });
    }
    // The kept obstacles (`kept`), or those the trace leaves out.
    bool Obstacles(const internal::Trace* trace, bool kept) {
      return Ask(memo_ ? (kept ? &memo_->kept : &memo_->out) : nullptr,
                 [&] { return im_.ObstaclesCollide(link_, X_WL_, box_, trace, kept); });
    }

   private:
    template <class F>
    static bool Ask(signed char* slot, F ask) {
      if (!slot) return ask();
      if (*slot < 0) *slot = ask() ? 1 : 0;
      return *slot == 1;
    }
    const Impl& im_;
    int link_;
    const Eigen::Isometry3d& X_WL_;
    LinkMemo* memo_ = nullptr;
    Eigen::AlignedBox3d box_;
  };

  // What the link collides with at X_WL (see internal::Hit): the object, else the kept obstacles,
  // else those the trace leaves out (an answer that then rests on them).
  internal::Hit LinkHit(int link, const Eigen::Isometry3d& X_WL, internal::Trace* trace,
                        std::vector<LinkMemo>* memo) const {
    internal::Hit h;
    if (!links[link]) return h;
    LinkQuery query(*this, link, X_WL, memo);
    h.object = query.Object();
    if (h.object) return h;
    h.obstacle = query.Obstacles(trace, true);
    if (!h.obstacle && query.Obstacles(trace, false)) h.obstacle = trace->relied = true;
    return h;
  }

  // Whether any of the links `which` collides with anything with the hand at X_WH and the links
  // at X_HL (only the entries of `which` are read): the object and kept obstacles for every link
  // first, then what the trace leaves out (an answer that then rests on it). With `last_hit`
  // (shortcuts), the link that hit last is asked first and a link that hits is written there:
  // the answer does not depend on the order, and the next pose's hit is most often that link's.
  bool HandCollides(const Eigen::Isometry3d& X_WH, const std::vector<Eigen::Isometry3d>& X_HL,
                    const std::vector<int>& which, internal::Trace* trace,
                    std::vector<LinkMemo>* memo, int* last_hit = nullptr) const {
    std::vector<std::optional<LinkQuery>> queries(which.size());
    std::vector<Eigen::Isometry3d> X_WL(which.size());
    size_t first = 0;
    if (last_hit) {
      while (first < which.size() && which[first] != *last_hit) ++first;
      if (first == which.size()) first = 0;
    }
    for (size_t i = 0; i < which.size(); ++i) {
      // `first`, then the others in order.
      const size_t k = i == 0 ? first : (i <= first ? i - 1 : i);
      const int l = which[k];
      if (!links[l]) continue;
      X_WL[k] = X_WH * X_HL[l];
      queries[k].emplace(*this, l, X_WL[k], memo);
      if (queries[k]->Object() || queries[k]->Obstacles(trace, true)) {
        if (last_hit) *last_hit = l;
        return true;
      }
    }
    if (!trace || (!trace->left_out && !trace->voxels_left_out)) return false;
    for (size_t k = 0; k < which.size(); ++k) {
      if (queries[k] && queries[k]->Obstacles(trace, false)) return trace->relied = true;
    }
    return false;
  }
};

GraspTester::GraspTester(const hand::HandModel& hand, GraspScene scene, TesterOptions options)
    : hand_(hand), scene_(std::move(scene)), options_(options), impl_(std::make_unique<Impl>()) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("TesterOptions: " + error);
  if (scene_.object_W.empty()) throw std::invalid_argument("GraspTester: the object mesh is empty");
  scene_.object_W.Validate("GraspTester object mesh");
  // Meshes built already must be the scene's: the same counts, in the same order.
  auto check_built = [](const CollisionMesh* built, const model::TriangleMesh& mesh,
                        const std::string& what) {
    const size_t v = built ? built->vertices : 0, t = built ? built->triangles : 0;
    if (t != mesh.triangles.size() || (built && v != mesh.vertices.size())) {
      throw std::invalid_argument("GraspTester: " + what + " was not built from its mesh (" +
                                  std::to_string(v) + " vertices and " + std::to_string(t) +
                                  " triangles, against " + std::to_string(mesh.vertices.size()) +
                                  " and " + std::to_string(mesh.triangles.size()) + ")");
    }
  };
  if (scene_.object_built) check_built(scene_.object_built.get(), scene_.object_W, "object_built");
  if (!scene_.obstacles_built.empty()) {
    if (scene_.obstacles_built.size() != scene_.obstacles_W.size()) {
      throw std::invalid_argument("GraspTester: obstacles_built has " +
                                  std::to_string(scene_.obstacles_built.size()) + " entries for " +
                                  std::to_string(scene_.obstacles_W.size()) + " obstacles_W");
    }
    for (size_t i = 0; i < scene_.obstacles_W.size(); ++i) {
      check_built(scene_.obstacles_built[i].get(), scene_.obstacles_W[i],
                  "obstacles_built[" + std::to_string(i) + "]");
    }
  }
  // The object's two trees (0.05-0.07 s each for 20k triangles) side by side, unless they are
  // built already.
  impl_->shortcuts = options_.shortcuts;
  if (scene_.object_built) {
    impl_->object_obb = scene_.object_built->tree;
    impl_->object = scene_.object_built->distance_tree;
  }
  model::ParallelFor(2, options_.threads, [&](int i) {
    if (i == 0 && !impl_->object) impl_->object = MeshBvh<fcl::OBBRSSd>(scene_.object_W);
    if (i == 1 && !impl_->object_obb) impl_->object_obb = MeshBvh<fcl::OBBd>(scene_.object_W);
  });
  for (size_t i = 0; i < scene_.obstacles_W.size(); ++i) {
    std::shared_ptr<const CollisionMesh> built = scene_.obstacles_built.empty()
                                                     ? BuildCollisionMesh(scene_.obstacles_W[i])
                                                     : scene_.obstacles_built[i];
    if (built) {
      impl_->obstacles.push_back(built->tree);
      impl_->obstacle_index.push_back(static_cast<int>(i));
    }
  }
  if (scene_.obstacle_voxels_built) {
    const VoxelObstacles& v = *scene_.obstacle_voxels_built;
    if (v.count != scene_.obstacle_voxels_W.centers_W.size() ||
        v.resolution != scene_.obstacle_voxels_W.resolution) {
      throw std::invalid_argument(
          "GraspTester: obstacle_voxels_built was not built from obstacle_voxels_W (" +
          std::to_string(v.count) + " voxels of " + std::to_string(v.resolution) + " m, against " +
          std::to_string(scene_.obstacle_voxels_W.centers_W.size()) + " of " +
          std::to_string(scene_.obstacle_voxels_W.resolution) + " m)");
    }
    if (v.tree) impl_->voxels = scene_.obstacle_voxels_built;
  } else if (!scene_.obstacle_voxels_W.empty()) {
    impl_->voxels = BuildVoxelObstacles(scene_.obstacle_voxels_W);
  }
  for (const auto& link : hand_.links()) {
    impl_->links.push_back(MeshBvh<fcl::OBBRSSd>(link.collision_L));
    impl_->link_boxes_L.push_back(link.collision_L.Bounds());
    impl_->link_shapes.emplace_back();
    for (const auto& piece : link.pieces_L) {
      impl_->link_shapes.back().emplace_back(internal::MakeShape(piece.shape), piece.X_LG);
    }
    impl_->link_friction.push_back(FrictionCoefficient(link.material, scene_.object_material));
  }
  for (const auto& f : hand_.fingers()) {
    Impl::FingerInfo info;
    info.proximal_joint = f.proximal_joint;
    info.distal_joint = f.distal_joint;
    if (f.distal_joint < 0) {
      // links() is depth first: the links the joint carries follow its child, and a link whose
      // parent joint is fixed belongs to its parent's finger.
      info.jaw = true;
      info.proximal_link = info.distal_link = hand_.joints()[f.proximal_joint].child_link;
      info.ratio = info.r_proximal = info.r_distal = info.r_distal_from_proximal = 0;
      info.jaw_links.push_back(info.proximal_link);
      for (size_t l = info.proximal_link + 1; l < hand_.links().size(); ++l) {
        const auto& j = hand_.joints()[hand_.links()[l].parent_joint];
        if (j.moves() || std::find(info.jaw_links.begin(), info.jaw_links.end(), j.parent_link) ==
                             info.jaw_links.end()) {
          break;
        }
        info.jaw_links.push_back(static_cast<int>(l));
      }
      impl_->fingers.push_back(info);
      continue;
    }
    const auto& jp = hand_.joints()[f.proximal_joint];
    const auto& jd = hand_.joints()[f.distal_joint];
    info.proximal_link = hand_.LinkIndex(jp.child);
    info.distal_link = hand_.LinkIndex(jd.child);
    info.ratio = f.distal_ratio;
    info.r_proximal = info.r_distal = 0;
    double distal_norm = 0;
    for (const auto& v : hand_.links()[info.proximal_link].collision_L.vertices) {
      info.r_proximal =
          std::max(info.r_proximal, internal::RadialDistance(v, jp.axis_J.normalized()));
    }
    for (const auto& v : hand_.links()[info.distal_link].collision_L.vertices) {
      info.r_distal = std::max(info.r_distal, internal::RadialDistance(v, jd.axis_J.normalized()));
      distal_norm = std::max(distal_norm, v.norm());
    }
    info.r_distal_from_proximal = jd.X_PJ.translation().norm() + distal_norm;
    info.chain_base = jp.parent_link;
    for (int link = info.distal_link; link != info.chain_base && link > 0;) {
      const int j = hand_.links()[link].parent_joint;
      info.chain.insert(info.chain.begin(), j);
      link = hand_.joints()[j].parent_link;
    }
    if (info.chain.empty() || info.chain.front() != f.proximal_joint) info.chain.clear();
    impl_->fingers.push_back(info);
  }
}

GraspTester::~GraspTester() = default;

hand::HandState GraspTester::OpenState(const GraspCandidate& candidate) const {
  return hand::StateFromDofs(
      hand_, hand::JawOpeningDofs(hand_, hand_.Preshape(candidate.preshape), candidate.opening));
}

double GraspTester::PreshapeReach(const std::string& preshape) const {
  const hand::HandState state = hand::StateFromDofs(hand_, hand_.Preshape(preshape));
  const auto X_HL = hand::LinkPoses(hand_, state);
  double reach = 0;
  for (size_t l = 0; l < X_HL.size(); ++l) {
    for (const auto& v : hand_.links()[l].collision_L.vertices) {
      reach = std::max(reach, (X_HL[l] * v).z());
    }
  }
  return reach;
}

double GraspTester::PalmRadius() const {
  const Eigen::Isometry3d X_HR = hand::LinkPoses(
      hand_, hand::StateFromDofs(hand_, Eigen::VectorXd::Zero(hand_.dofs().size())))[0];
  double radius = 0;
  for (const auto& v : hand_.links()[0].collision_L.vertices) {
    radius = std::max(radius, (X_HR * v).head<2>().norm());
  }
  return radius;
}

GraspResult GraspTester::Test(const GraspCandidate& candidate) const {
  return Run(candidate, nullptr);
}

GraspResult GraspTester::Test(const GraspCandidate& candidate, const ObstaclesLeftOut& left_out,
                              bool* same_without) const {
  if (!same_without) throw std::invalid_argument("GraspTester::Test: same_without is null");
  if (left_out.meshes.size() > scene_.obstacles_W.size()) {
    throw std::invalid_argument("GraspTester::Test: left_out names " +
                                std::to_string(left_out.meshes.size()) + " obstacles of " +
                                std::to_string(scene_.obstacles_W.size()));
  }
  std::vector<char> out(impl_->obstacles.size(), 0);
  bool any = false;
  for (size_t i = 0; i < out.size(); ++i) {
    const size_t k = impl_->obstacle_index[i];
    out[i] = k < left_out.meshes.size() && left_out.meshes[k];
    any = any || out[i];
  }
  internal::Trace trace;
  trace.left_out = any ? &out : nullptr;
  trace.voxels_left_out = left_out.voxels;
  GraspResult r = Run(candidate, &trace);
  *same_without = !trace.relied;
  return r;
}

GraspResult GraspTester::Run(const GraspCandidate& candidate, internal::Trace* trace) const {
  const Impl& im = *impl_;
  const double tol = options_.contact_tolerance;
  GraspResult r;
  r.candidate = candidate;
  const hand::HandState open = OpenState(candidate);
  const int num_links = static_cast<int>(hand_.links().size());
  Eigen::Isometry3d X_WH = candidate.X_WH_start;
  const Eigen::Vector3d z_W = X_WH.linear().col(2);

  auto finish = [&](Outcome o, const hand::HandState& s) {
    r.outcome = o;
    r.X_WH = X_WH;
    r.closed = s;
    r.dofs.resize(static_cast<int>(hand_.dofs().size()));
    for (size_t d = 0; d < hand_.dofs().size(); ++d) r.dofs[d] = s.q[hand_.dofs()[d].joint];
    return r;
  };

  std::vector<int> all_links;
  for (int l = 0; l < num_links; ++l) all_links.push_back(l);
  // With shortcuts, each link's answers at its latest pose (Impl::LinkMemo).
  std::vector<Impl::LinkMemo> memo_storage(options_.shortcuts ? num_links : 0);
  std::vector<Impl::LinkMemo>* memo = options_.shortcuts ? &memo_storage : nullptr;
  // With shortcuts, the link whose collision answered the latest check that hit.
  int last_hit_storage = -1;
  int* last_hit = options_.shortcuts ? &last_hit_storage : nullptr;

  // 1. The start pose must be free.
  const std::vector<Eigen::Isometry3d> X_HL_open = hand::LinkPoses(hand_, open);
  if (im.HandCollides(X_WH, X_HL_open, all_links, trace, memo, last_hit)) {
    return finish(Outcome::kCollisionAtStart, open);
  }
  // With an arm, every palm pose must be reachable; each answer seeds the next (continuity).
  std::optional<Eigen::VectorXd> q_arm;
  auto reachable = [&](const Eigen::Isometry3d& X) {
    if (!scene_.arm) return true;
    std::optional<Eigen::VectorXd> q = scene_.arm->Reach(X, q_arm ? &*q_arm : nullptr);
    if (!q) return false;
    q_arm = std::move(q);
    return true;
  };
  if (!reachable(X_WH)) return finish(Outcome::kUnreachable, open);
  // 2. Approach along +z_H in steps no longer than max_step (shorter than any link is thick, so
  //    nothing is jumped over), then bisect the first colliding step down to the tolerance.
  {
    auto at = [&](double s) {
      Eigen::Isometry3d X = X_WH;
      X.translation() += s * z_W;
      return X;
    };
    double free = 0, hit = -1;
    while (free < options_.max_travel) {
      const double next = free + options_.max_step;
      if (im.HandCollides(at(next), X_HL_open, all_links, trace, memo, last_hit)) {
        hit = next;
        break;
      }
      free = next;
    }
    if (hit < 0) return finish(Outcome::kNoContact, open);
    while (hit - free > tol) {
      const double mid = 0.5 * (free + hit);
      (im.HandCollides(at(mid), X_HL_open, all_links, trace, memo, last_hit) ? hit : free) = mid;
    }
    // The arm follows the approach in the same steps.
    if (scene_.arm) {
      for (double t = options_.max_step; t < free + options_.max_step; t += options_.max_step) {
        if (!reachable(at(std::min(t, free)))) return finish(Outcome::kUnreachable, open);
      }
    }
    X_WH = at(free);
  }
  // 3. Close the fingers; back off when obstacles block them before they reach the object.
  for (int attempt = 0; attempt <= options_.max_backoffs; ++attempt) {
    hand::HandState s = open;
    bool blocked_by_obstacle = false;
    for (const auto& f : im.fingers) {
      if (f.jaw) {
        // A jaw closes along its joint toward the lower limit; one unit of the joint moves every
        // point of the finger by 1 m. Steps of max_step, bisection of the first colliding step;
        // anything touched stops it.
        const auto& j = hand_.joints()[f.proximal_joint];
        auto at = [&](double q) {
          hand::HandState to = s;
          to.q[f.proximal_joint] = q;
          return to;
        };
        while (s.q[f.proximal_joint] - j.lower > 1e-12) {
          const double q0 = s.q[f.proximal_joint];
          const double q1 = std::max(j.lower, q0 - options_.max_step);
          if (!im.HandCollides(X_WH, hand::LinkPoses(hand_, at(q1)), f.jaw_links, trace, memo,
                               last_hit)) {
            s = at(q1);
            continue;
          }
          double lo = q1, hi = q0;  // lo collides, hi is free
          while (hi - lo > tol) {
            const double mid = 0.5 * (lo + hi);
            (im.HandCollides(X_WH, hand::LinkPoses(hand_, at(mid)), f.jaw_links, trace, memo,
                             last_hit)
                 ? lo
                 : hi) = mid;
          }
          const auto X_HL = hand::LinkPoses(hand_, at(lo));
          for (const int l : f.jaw_links) {
            const internal::Hit hit = im.LinkHit(l, X_WH * X_HL[l], trace, memo);
            blocked_by_obstacle = blocked_by_obstacle || (hit.obstacle && !hit.object);
          }
          s = at(hi);
          break;
        }
        continue;
      }
      const auto& jp = hand_.joints()[f.proximal_joint];
      const auto& jd = hand_.joints()[f.distal_joint];
      // Moves the finger from s by t of (dp, dd) in joint space: returns the state.
      auto moved = [&](const hand::HandState& from, double dp, double dd) {
        hand::HandState to = from;
        to.q[f.proximal_joint] = std::min(jp.upper, from.q[f.proximal_joint] + dp);
        to.q[f.distal_joint] = std::min(jd.upper, from.q[f.distal_joint] + dd);
        return to;
      };
      // One phase of closing: joint velocities (vp, vd) in rad per unit of t, where one unit
      // moves no point of the finger by more than 1 m. Steps of max_step, bisection of the first
      // colliding step to the tolerance. Returns what stopped it (nothing: a joint limit).
      auto close = [&](double vp, double vd, internal::Hit* proximal, internal::Hit* distal) {
        const std::vector<int> links{f.proximal_link, f.distal_link};
        // The link poses at a state of this phase. Only the finger's two joints move, so with
        // shortcuts only its chain is posed again, from its base's pose at the phase's start
        // (the very products LinkPoses forms, so the same transforms bit for bit).
        std::vector<Eigen::Isometry3d> X_HL_at = hand::LinkPoses(hand_, s);
        const bool chain = options_.shortcuts && !f.chain.empty();
        auto poses = [&](const hand::HandState& at) -> const std::vector<Eigen::Isometry3d>& {
          if (!chain) return X_HL_at = hand::LinkPoses(hand_, at);
          for (const int j : f.chain) {
            const hand::Joint& joint = hand_.joints()[j];
            X_HL_at[joint.child_link] =
                X_HL_at[joint.parent_link] * hand::JointTransform(joint, at.q[j]);
          }
          return X_HL_at;
        };
        while (true) {
          const double room_p = vp > 0 ? (jp.upper - s.q[f.proximal_joint]) / vp : 1e9;
          const double room_d = vd > 0 ? (jd.upper - s.q[f.distal_joint]) / vd : 1e9;
          const double room = std::min(room_p, room_d);
          if (room <= 1e-12) return;  // a joint limit stops this phase
          const double step = std::min(options_.max_step, room);
          const hand::HandState next = moved(s, vp * step, vd * step);
          if (!im.HandCollides(X_WH, poses(next), links, trace, memo, last_hit)) {
            s = next;
            continue;
          }
          double lo = 0, hi = step;
          while (hi - lo > tol) {
            const double mid = 0.5 * (lo + hi);
            const hand::HandState at_mid = moved(s, vp * mid, vd * mid);
            (im.HandCollides(X_WH, poses(at_mid), links, trace, memo, last_hit) ? hi : lo) = mid;
          }
          const hand::HandState touching = moved(s, vp * hi, vd * hi);
          const auto& X_HL = poses(touching);
          *proximal = im.LinkHit(f.proximal_link, X_WH * X_HL[f.proximal_link], trace, memo);
          *distal = im.LinkHit(f.distal_link, X_WH * X_HL[f.distal_link], trace, memo);
          s = moved(s, vp * lo, vd * lo);
          return;
        }
      };
      // Coupled: the proximal joint at its rate, the distal one following at the ratio.
      const double reach = f.r_distal_from_proximal + f.ratio * f.r_distal;
      internal::Hit proximal, distal;
      close(1.0 / std::max(reach, f.r_proximal), f.ratio / std::max(reach, f.r_proximal), &proximal,
            &distal);
      if (distal.any()) {  // a contact on the distal link stops the finger
        blocked_by_obstacle = blocked_by_obstacle || (distal.obstacle && !distal.object);
        continue;
      }
      if (proximal.any()) {
        blocked_by_obstacle = blocked_by_obstacle || (proximal.obstacle && !proximal.object);
        if (!hand_.breakaway()) continue;
      }
      // Breakaway (or the proximal joint at its limit): the distal joint closes alone.
      internal::Hit unused;
      distal = internal::Hit{};
      close(0.0, 1.0 / f.r_distal, &unused, &distal);
      blocked_by_obstacle = blocked_by_obstacle || (distal.obstacle && !distal.object);
    }
    // Contacts with the object.
    const auto X_HL = hand::LinkPoses(hand_, s);
    std::vector<GraspContact> contacts;
    for (int l = 0; l < num_links; ++l) {
      const auto& link = hand_.links()[l];
      if (!link.can_contact || !im.links[l]) continue;
      const Eigen::Isometry3d X_WL = X_WH * X_HL[l];
      // Far links need no distance query (FCL's mesh distance is slow at range): the link's box
      // in its own frame, grown by the touch distance, contains every point that near the link.
      {
        const Eigen::AlignedBox3d& b = im.link_boxes_L[l];
        const fcl::Boxd grown(b.sizes() + Eigen::Vector3d::Constant(2 * options_.touch_distance));
        Eigen::Isometry3d X_WB = X_WL;
        X_WB.translation() = X_WL * b.center();
        fcl::CollisionResultd near;
        fcl::collide(&grown, X_WB, im.object_obb.get(), Eigen::Isometry3d::Identity(),
                     fcl::CollisionRequestd(), near);
        if (!near.isCollision()) continue;
      }
      fcl::DistanceRequestd request(true);
      // Started at a bound just above the touch distance, FCL's search prunes what cannot come
      // nearer than that, and finds the same nearest pair as from infinity whenever that pair is
      // within the touch distance (the only answers used; see kDistanceBoundMargin).
      const double bound = options_.shortcuts
                               ? options_.touch_distance + internal::kDistanceBoundMargin
                               : std::numeric_limits<double>::max();
      fcl::DistanceResultd result(bound);
      fcl::distance(im.links[l].get(), X_WL, im.object.get(), Eigen::Isometry3d::Identity(),
                    request, result);
      if (result.min_distance > options_.touch_distance) continue;
      std::vector<Eigen::Vector3d> points{result.nearest_points[1]};
      std::vector<int> faces{static_cast<int>(result.b2)};
      // Further points where the link lies flat on the object: its vertices that touch too.
      const fcl::Sphered probe(1e-6), shell(options_.touch_distance);
      for (const auto& v_L : link.collision_L.vertices) {
        Eigen::Isometry3d X_WV = Eigen::Isometry3d::Identity();
        X_WV.translation() = X_WL * v_L;
        // A cheap collision test of the touch ball first: most vertices are far from the object.
        // With shortcuts, a vertex whose ball misses the tree's boxes is not asked of FCL.
        if (options_.shortcuts &&
            !im.BallMayTouch(X_WV.translation(), options_.touch_distance + internal::kBallMargin)) {
          continue;
        }
        fcl::CollisionResultd near;
        fcl::collide(&shell, X_WV, im.object_obb.get(), Eigen::Isometry3d::Identity(),
                     fcl::CollisionRequestd(), near);
        if (!near.isCollision()) continue;
        fcl::DistanceResultd vr(bound);
        // Mesh first: FCL 0.7's mesh-shape distance reports the mesh's triangle in b1 and its
        // point, in W, in nearest_points[0] (whatever the order; the shape's point is local).
        fcl::distance(im.object.get(), Eigen::Isometry3d::Identity(), &probe, X_WV, request, vr);
        if (vr.min_distance > options_.touch_distance) continue;
        const Eigen::Vector3d p = vr.nearest_points[0];
        bool duplicate = false;
        for (const auto& q : points) duplicate = duplicate || (q - p).norm() < 1e-3;
        if (!duplicate) {
          points.push_back(p);
          faces.push_back(static_cast<int>(vr.b1));
        }
      }
      for (size_t k = 0; k < points.size(); ++k) {
        if (faces[k] < 0 || faces[k] >= static_cast<int>(scene_.object_W.triangles.size())) {
          throw std::logic_error("GraspTester: FCL reported triangle " + std::to_string(faces[k]) +
                                 " of a mesh of " +
                                 std::to_string(scene_.object_W.triangles.size()));
        }
        GraspContact c;
        c.link = link.name;
        c.contact.p_W = points[k];
        c.contact.nhat_W = -scene_.object_W.FaceNormal(faces[k]);
        c.contact.friction = im.link_friction[l];
        c.contact.link = l;
        contacts.push_back(c);
      }
    }
    if (!contacts.empty()) {
      r.backoffs = attempt;
      if (!reachable(X_WH)) return finish(Outcome::kUnreachable, s);
      if (q_arm) r.arm_joints = *q_arm;
      r.contacts = std::move(contacts);
      QualityOptions q;
      q.edges = options_.friction_edges;
      q.center = scene_.center_W;
      q.torque_scale = scene_.torque_scale;
      q.compute_volume = options_.compute_volume;
      if (options_.compute_lift) q.lift_direction = scene_.up_W;
      std::vector<Contact> cs;
      for (const auto& c : r.contacts) cs.push_back(c.contact);
      r.quality = EvaluateQuality(cs, q);
      return finish(Outcome::kEvaluated, s);
    }
    if (!blocked_by_obstacle) return finish(Outcome::kNoContact, s);
    X_WH.translation() -= options_.backoff_step * z_W;
    r.backoffs = attempt + 1;
  }
  return finish(Outcome::kBlocked, open);
}

}  // namespace planning
