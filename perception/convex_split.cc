// PCL's supervoxels, LCCP and kd-tree for this file's own point type come from PCL's headers.
#define PCL_NO_PRECOMPILE

#include "perception/convex_split.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/lccp_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include "perception/planar_hull.h"

// The supervoxels' point type. PCL defines its voxel containers' point sums for its own point types
// inside libpcl_segmentation, which no program of the project loads (pcl_templates.cc); for a point
// type of one's own, one defines them (octree_pointcloud_adjacency_container.h says so). Like
// pcl::PointXYZ, it starts at the origin with w = 1.
namespace perception {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"  // PCL_ADD_POINT4D's anonymous struct, as PCL's types
struct EIGEN_ALIGN16 VoxelPoint {
  PCL_ADD_POINT4D;
  VoxelPoint() {
    x = y = z = 0.0f;
    data[3] = 1.0f;
  }
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};
#pragma GCC diagnostic pop
}  // namespace perception
POINT_CLOUD_REGISTER_POINT_STRUCT(perception::VoxelPoint, (float, x, x)(float, y, y)(float, z, z))

namespace pcl::octree {
// A voxel's centroid: the sum of its points (in the order they are added), then over their count.
template <>
void OctreePointCloudAdjacencyContainer<perception::VoxelPoint,
                                        SupervoxelClustering<perception::VoxelPoint>::VoxelData>::
    addPoint(const perception::VoxelPoint& p) {
  ++num_points_;
  data_.xyz_[0] += p.x;
  data_.xyz_[1] += p.y;
  data_.xyz_[2] += p.z;
}
template <>
void OctreePointCloudAdjacencyContainer<
    perception::VoxelPoint,
    SupervoxelClustering<perception::VoxelPoint>::VoxelData>::computeData() {
  data_.xyz_ /= static_cast<float>(num_points_);
}
}  // namespace pcl::octree

namespace perception {
namespace {

std::string Bad(const std::string& field, const std::string& value, const std::string& rule) {
  return "ConvexSplitOptions: " + field + " must be " + rule + "; got " + value;
}

// A convex piece of the cluster.
struct Piece {
  std::vector<int> indices;
  double lowest = INFINITY, highest = -INFINITY;
  std::vector<Eigen::Vector2d> hull;
  bool stands = false;
};

// Segments of this many supervoxels or fewer join their largest neighbour (LCCP's own rule).
constexpr size_t kMinSegmentSupervoxels = 3;

// LCCP's merge of small segments, independent of the order its graph keeps: each segment is
// named by its smallest supervoxel label; the small segment of the smallest name whose largest
// neighbour (of the smallest name among equals) is no smaller joins it, until none is left that
// has a neighbour.
void MergeSmallSegments(const std::multimap<std::uint32_t, std::uint32_t>& adjacency,
                        std::map<std::uint32_t, std::uint32_t>* segment_of) {
  std::map<std::uint32_t, std::uint32_t> name;  // LCCP's segment label -> smallest supervoxel
  for (const auto& [sv, seg] : *segment_of) name.emplace(seg, sv);  // ascending sv: first wins
  for (auto& [sv, seg] : *segment_of) seg = name[seg];
  for (;;) {
    std::map<std::uint32_t, size_t> size;
    for (const auto& [sv, seg] : *segment_of) ++size[seg];
    std::map<std::uint32_t, std::set<std::uint32_t>> neighbours;
    for (const auto& [a, b] : adjacency) {
      const auto ia = segment_of->find(a), ib = segment_of->find(b);
      if (ia == segment_of->end() || ib == segment_of->end() || ia->second == ib->second) continue;
      neighbours[ia->second].insert(ib->second);
      neighbours[ib->second].insert(ia->second);
    }
    std::optional<std::pair<std::uint32_t, std::uint32_t>> merge;  // small segment -> target
    for (const auto& [seg, count] : size) {
      if (count > kMinSegmentSupervoxels || neighbours[seg].empty()) continue;
      std::uint32_t target = 0;
      size_t most = 0;
      for (std::uint32_t other : neighbours[seg]) {
        if (size[other] > most) {
          most = size[other];
          target = other;
        }
      }
      if (most < count) continue;  // its smaller neighbours join it instead
      merge.emplace(seg, target);
      break;
    }
    if (!merge) return;
    for (auto& [sv, seg] : *segment_of)
      if (seg == merge->first) seg = merge->second;
  }
}

}  // namespace

bool ConvexSplitOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  const std::pair<const char*, double> lengths[] = {{"voxel", voxel},
                                                    {"seed", seed},
                                                    {"stand_distance", stand_distance},
                                                    {"min_height", min_height}};
  for (const auto& [name, v] : lengths)
    if (!std::isfinite(v) || v <= 0) return fail(Bad(name, std::to_string(v), "finite and > 0"));
  if (!(concavity_tolerance > 0 && concavity_tolerance < M_PI / 2))
    return fail(Bad("concavity_tolerance", std::to_string(concavity_tolerance), "in (0, pi/2)"));
  if (min_points < 1) return fail(Bad("min_points", std::to_string(min_points), ">= 1"));
  return true;
}

std::vector<ConvexPart> SplitConvex(const PointCloud& cluster, const Eigen::Vector4d& support,
                                    const ConvexSplitOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (!support.allFinite() || std::abs(support.head<3>().norm() - 1.0) > 1e-6)
    throw std::invalid_argument("SplitConvex: the support must be finite with a unit normal");
  const size_t n = cluster.size();
  if (!cluster.has_normals() || n < 2 * static_cast<size_t>(options.min_points)) return {};
  if (cluster.normals.size() != n)
    throw std::invalid_argument("SplitConvex: the cluster's normals are not one per point");

  auto cloud = std::make_shared<pcl::PointCloud<VoxelPoint>>();
  auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
  cloud->reserve(n);
  normals->reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& p = cluster.points[i];
    Eigen::Vector3f nn = cluster.normals[i];
    if (!nn.allFinite()) nn = support.head<3>().cast<float>();  // faces nowhere: up
    VoxelPoint v;
    v.getVector3fMap() = p;
    cloud->push_back(v);
    normals->push_back(pcl::Normal(nn.x(), nn.y(), nn.z()));
  }

  pcl::SupervoxelClustering<VoxelPoint> super(static_cast<float>(options.voxel),
                                              static_cast<float>(options.seed));
  super.setUseSingleCameraTransform(false);
  super.setInputCloud(cloud);
  super.setNormalCloud(normals);
  super.setColorImportance(0.0f);
  super.setSpatialImportance(1.0f);
  super.setNormalImportance(4.0f);
  std::map<std::uint32_t, pcl::Supervoxel<VoxelPoint>::Ptr> supervoxels;
  super.extract(supervoxels);
  if (supervoxels.size() < 2) return {};
  std::multimap<std::uint32_t, std::uint32_t> adjacency;
  super.getSupervoxelAdjacency(adjacency);

  pcl::LCCPSegmentation<VoxelPoint> lccp;
  lccp.setConcavityToleranceThreshold(
      static_cast<float>(options.concavity_tolerance * 180.0 / M_PI));
  lccp.setSanityCheck(true);
  lccp.setSmoothnessCheck(true, static_cast<float>(options.voxel), static_cast<float>(options.seed),
                          0.1f);
  lccp.setKFactor(options.extended_convexity ? 1 : 0);
  lccp.setInputSupervoxels(supervoxels, adjacency);
  // LCCP keeps its supervoxels in a graph ordered by memory address: its segment labels, and the
  // merge of small segments that follows them, depend on the heap's layout. The convex grouping
  // itself does not; the merge is done here, in the supervoxels' label order.
  lccp.setMinSegmentSize(0);
  lccp.segment();
  std::map<std::uint32_t, std::uint32_t> segment_of;  // supervoxel label -> segment
  lccp.getSupervoxelToSegmentMap(segment_of);
  MergeSmallSegments(adjacency, &segment_of);
  pcl::PointCloud<pcl::PointXYZL>::Ptr labelled = super.getLabeledCloud();
  if (labelled->size() != n) return {};
  for (auto& p : *labelled) {
    const auto it = segment_of.find(p.label);
    p.label = it == segment_of.end() ? 0 : it->second;
  }

  // The pieces, in the order of their first point; unlabelled points (label 0) are in none.
  std::map<std::uint32_t, int> piece_of;
  std::vector<Piece> pieces;
  double lowest = INFINITY;
  for (size_t i = 0; i < n; ++i) {
    const double h = Height(support, cluster.points[i]);
    lowest = std::min(lowest, h);
    const std::uint32_t label = (*labelled)[i].label;
    if (label == 0) continue;
    auto [it, added] = piece_of.emplace(label, static_cast<int>(pieces.size()));
    if (added) pieces.emplace_back();
    Piece& piece = pieces[it->second];
    piece.indices.push_back(static_cast<int>(i));
    piece.lowest = std::min(piece.lowest, h);
    piece.highest = std::max(piece.highest, h);
  }
  const PlaneCoordinates across(support.head<3>());
  auto projected = [&](int i) { return across(cluster.points[i]); };
  std::vector<int> standing;
  for (size_t k = 0; k < pieces.size(); ++k) {
    Piece& piece = pieces[k];
    piece.stands = static_cast<int>(piece.indices.size()) >= options.min_points &&
                   piece.lowest <= lowest + options.stand_distance &&
                   piece.highest >= options.min_height;
    if (!piece.stands) continue;
    std::vector<Eigen::Vector2d> q;
    for (int i : piece.indices) q.push_back(projected(i));
    piece.hull = ConvexHull2(std::move(q));
    standing.push_back(static_cast<int>(k));
  }
  // A piece whose outline lies inside a larger standing piece's is part of it (an inner wall);
  // decided on the pieces standing before this rule, so the order does not matter.
  std::vector<bool> inner(pieces.size(), false);
  for (int a : standing) {
    for (int b : standing) {
      if (a == b || pieces[b].indices.size() <= pieces[a].indices.size()) continue;
      size_t inside = 0;
      for (int i : pieces[a].indices) inside += InsideHull(pieces[b].hull, projected(i), 0.0);
      if (inside * 2 > pieces[a].indices.size()) {
        inner[a] = true;
        break;
      }
    }
  }
  for (size_t k = 0; k < pieces.size(); ++k)
    if (inner[k]) pieces[k].stands = false;
  standing.erase(
      std::remove_if(standing.begin(), standing.end(), [&](int k) { return !pieces[k].stands; }),
      standing.end());
  if (standing.size() < 2) return {};

  // Every point to the standing piece of the point nearest it.
  auto seeds = std::make_shared<pcl::PointCloud<VoxelPoint>>();
  std::vector<int> seed_part;
  for (size_t s = 0; s < standing.size(); ++s) {
    for (int i : pieces[standing[s]].indices) {
      seeds->push_back((*cloud)[i]);
      seed_part.push_back(static_cast<int>(s));
    }
  }
  pcl::KdTreeFLANN<VoxelPoint> tree;
  tree.setInputCloud(seeds);
  std::vector<int> part_of(n, -1);
  for (size_t s = 0; s < standing.size(); ++s)
    for (int i : pieces[standing[s]].indices) part_of[i] = static_cast<int>(s);
  std::vector<int> nearest(1);
  std::vector<float> d2(1);
  for (size_t i = 0; i < n; ++i) {
    if (part_of[i] >= 0) continue;
    if (tree.nearestKSearch((*cloud)[i], 1, nearest, d2) == 1) part_of[i] = seed_part[nearest[0]];
  }
  std::vector<ConvexPart> out(standing.size());
  for (size_t i = 0; i < n; ++i)
    if (part_of[i] >= 0) out[part_of[i]].indices.push_back(static_cast<int>(i));
  std::sort(out.begin(), out.end(),
            [](const ConvexPart& a, const ConvexPart& b) { return a.indices[0] < b.indices[0]; });
  for (size_t s = 0; s < out.size(); ++s) {
    out[s].message = "split at a crease, convex piece " + std::to_string(s + 1) + " of " +
                     std::to_string(out.size()) + " standing side by side";
  }
  return out;
}

}  // namespace perception
