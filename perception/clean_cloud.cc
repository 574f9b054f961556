#include "perception/clean_cloud.h"

#include <pcl/common/centroid.h>
#include <pcl/common/common.h>
#include <pcl/common/eigen.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <string>

#include "model/parallel_for.h"
#include "model/radix_sort.h"
#include "model/stopwatch.h"

namespace perception {
namespace internal {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

Cloud::Ptr ToPcl(const std::vector<Eigen::Vector3f>& points) {
  auto c = std::make_shared<Cloud>();
  c->resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) (*c)[i].getVector3fMap() = points[i];
  c->width = static_cast<std::uint32_t>(points.size());
  c->height = 1;
  c->is_dense = true;
  return c;
}

// pcl::VoxelGrid returns its input unchanged (with a warning) when the voxel count of the bounding
// box overflows int32. Its voxels are the global cells floor(p / leaf), so splitting the cloud at a
// voxel boundary and filtering the halves gives the same voxels: recurse until each part fits.
void VoxelFilter(const Cloud::Ptr& in, double leaf, Cloud* out) {
  if (in->empty()) return;
  const float l = static_cast<float>(leaf);
  const float inv = 1.0f / l;  // the float arithmetic VoxelGrid bins with
  auto cell = [inv](float v) { return static_cast<double>(std::floor(v * inv)); };
  Eigen::Vector4f lo, hi;
  pcl::getMinMax3D(*in, lo, hi);
  Eigen::Array3d span;  // voxel index range per axis
  for (int k = 0; k < 3; ++k) span[k] = cell(hi[k]) - cell(lo[k]);
  // +2 per axis covers VoxelGrid's own (max - min) / leaf + 1 count.
  if ((span + 2).prod() < static_cast<double>(std::numeric_limits<std::int32_t>::max()) ||
      span.maxCoeff() < 1) {
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(in);
    grid.setLeafSize(l, l, l);
    Cloud part;
    grid.filter(part);
    *out += part;
    return;
  }
  int axis = 0;
  span.maxCoeff(&axis);
  const double split = cell(lo[axis]) + std::floor(span[axis] / 2) + 1;  // both halves non-empty
  auto a = std::make_shared<Cloud>(), b = std::make_shared<Cloud>();
  for (const auto& p : *in) (cell(p.data[axis]) < split ? a : b)->push_back(p);
  VoxelFilter(a, leaf, out);
  VoxelFilter(b, leaf, out);
}

// Work chunks for `threads` threads: a few per thread so that uneven chunks even out.
int Chunks(size_t n, int threads) {
  if (threads < 1) {
    throw std::invalid_argument("CloudNeighbours: threads must be >= 1; got " +
                                std::to_string(threads));
  }
  return static_cast<int>(std::min<size_t>(n, threads == 1 ? 1 : 4 * threads));
}

// Exact k nearest neighbours on a grid of cubes, for the outlier statistics: each query's
// candidates are the points of the 3x3x3 cells around its own, shared by the queries of a cell.
// Its `want` smallest squared distances are the kd-tree's when the largest of them is below the
// squared distance to the block's faces (then no point outside the block can come nearer); the
// distances are float sums in the order FLANN's L2_Simple adds them, (dx² + dy²) + dz², so the
// values are the tree's to the bit. Queries the block cannot settle (sparse places, outliers) go
// back to the tree.
class KnnGrid {
 public:
  struct Scratch {
    std::vector<float> x, y, z, d2;
  };

  // The cell edge: 1.2 times the median distance of the want-th neighbour on a sample of points
  // (by brute force: the sample is small), so that the 27 cells around a query hold about a
  // hundred candidates and settle nearly every query.
  KnnGrid(const std::vector<Eigen::Vector3f>& points, int want, int threads)
      : points_(points), want_(want) {
    const int n = static_cast<int>(points.size());
    const int samples = std::min(n, 24);
    std::vector<float> reach(samples);
    model::ParallelFor(samples, threads, [&](int s) {
      const Eigen::Vector3f& q = points[static_cast<int64_t>(n) * (2 * s + 1) / (2 * samples)];
      std::vector<float> nearest(want, std::numeric_limits<float>::infinity());  // a max-heap
      for (const auto& p : points) {
        const float d2 = (q - p).squaredNorm();
        if (d2 < nearest.front()) {
          std::pop_heap(nearest.begin(), nearest.end());
          nearest.back() = d2;
          std::push_heap(nearest.begin(), nearest.end());
        }
      }
      reach[s] = nearest.front();
    });
    if (reach.empty()) return;
    std::nth_element(reach.begin(), reach.begin() + reach.size() / 2, reach.end());
    edge_ = 1.2 * std::sqrt(static_cast<double>(reach[reach.size() / 2]));
    if (!(edge_ > 0) || !std::isfinite(edge_)) return;
    inv_ = 1.0 / edge_;
    Eigen::Array3d lo = Eigen::Array3d::Constant(kInf), hi = -lo;
    for (const auto& p : points) {
      if (!p.allFinite()) return;
      const Eigen::Array3d c = Cell(p);
      lo = lo.min(c);
      hi = hi.max(c);
    }
    // Bits per axis for the cell indices, with a free cell on either side so that a
    // neighbour's index stays in range.
    for (int k = 0; k < 3; ++k) {
      int b = 1;
      while (b < 20 && std::ldexp(1.0, b) < hi[k] - lo[k] + 3) ++b;
      if (std::ldexp(1.0, b) < hi[k] - lo[k] + 3) return;  // too fine a grid: the tree
      width_[k] = b;
    }
    shift_y_ = width_[2];
    shift_x_ = width_[2] + width_[1];
    origin_ = lo - 1;
    keys_.resize(n);
    std::vector<std::pair<uint64_t, int>> coded(n);
    for (int i = 0; i < n; ++i) coded[i] = {keys_[i] = Key(points[i]), i};
    model::StableSortByCode(&coded);
    order_.resize(n);
    sorted_.resize(n);
    for (int i = 0; i < n; ++i) sorted_[i] = coded[i].first, order_[i] = coded[i].second;
    usable_ = true;
  }

  // The positions in `indices`, grouped cell by cell (in one cell, in their order).
  std::vector<int> Group(const std::vector<int>& indices) const {
    std::vector<int> pos(indices.size());
    if (!usable_) {
      std::iota(pos.begin(), pos.end(), 0);
      return pos;
    }
    std::vector<std::pair<uint64_t, int>> coded(indices.size());
    for (size_t j = 0; j < indices.size(); ++j) {
      coded[j] = {keys_[indices[j]], static_cast<int>(j)};
    }
    model::StableSortByCode(&coded);
    for (size_t j = 0; j < coded.size(); ++j) pos[j] = coded[j].second;
    return pos;
  }

  // `chunks` + 1 boundaries into `pos` of about equal parts, each at a change of cell.
  std::vector<size_t> Split(const std::vector<int>& pos, const std::vector<int>& indices,
                            int chunks) const {
    std::vector<size_t> b(chunks + 1, pos.size());
    b[0] = 0;
    for (int c = 1; c < chunks; ++c) {
      size_t at = std::max(b[c - 1], pos.size() * c / chunks);
      while (usable_ && at > b[c - 1] && at < pos.size() &&
             keys_[indices[pos[at]]] == keys_[indices[pos[at - 1]]]) {
        ++at;
      }
      b[c] = at;
    }
    return b;
  }

  // f(j, nearest) for the positions pos[begin, end): nearest the `want` smallest squared
  // distances of point indices[j] to the cloud's points (itself too), ascending; null where the
  // grid cannot tell.
  template <class F>
  void ForEach(const std::vector<int>& pos, const std::vector<int>& indices, size_t begin,
               size_t end, Scratch* s, F&& f) const {
    size_t a = begin;
    while (a < end) {
      size_t b = a + 1;
      while (usable_ && b < end && keys_[indices[pos[b]]] == keys_[indices[pos[a]]]) ++b;
      if (!usable_ || !Gather(keys_[indices[pos[a]]], s)) {
        for (size_t j = a; j < b; ++j) f(pos[j], nullptr);
        a = b;
        continue;
      }
      const size_t m = s->x.size();
      s->d2.resize(m);
      for (size_t j = a; j < b; ++j) {
        const Eigen::Vector3f& q = points_[indices[pos[j]]];
        if (m < static_cast<size_t>(want_)) {
          f(pos[j], nullptr);
          continue;
        }
        for (size_t c = 0; c < m; ++c) {
          const float dx = q.x() - s->x[c], dy = q.y() - s->y[c], dz = q.z() - s->z[c];
          s->d2[c] = dx * dx + dy * dy + dz * dz;
        }
        std::nth_element(s->d2.begin(), s->d2.begin() + (want_ - 1), s->d2.begin() + m);
        std::sort(s->d2.begin(), s->d2.begin() + (want_ - 1));
        // The block's faces less a margin for the round-off of the cell indices and of the
        // float distances.
        const Eigen::Array3d c = Cell(q), p = q.cast<double>().array();
        const double face =
            std::min((p - (c - 1) * edge_).minCoeff(), ((c + 2) * edge_ - p).minCoeff()) -
            1e-6 * edge_;
        const double worst = s->d2[want_ - 1];
        f(pos[j], face > 0 && worst < face * face * (1 - 1e-6) ? s->d2.data() : nullptr);
      }
      a = b;
    }
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  static constexpr size_t kMaxCandidates = 4096;  // more in one block: the tree is cheaper

  Eigen::Array3d Cell(const Eigen::Vector3f& p) const {
    return (p.cast<double>().array() * inv_).floor();
  }
  uint64_t Key(const Eigen::Vector3f& p) const {
    const Eigen::Array3d c = Cell(p) - origin_;
    return (static_cast<uint64_t>(c[0]) << shift_x_) | (static_cast<uint64_t>(c[1]) << shift_y_) |
           static_cast<uint64_t>(c[2]);
  }

  // The points of the 27 cells around the cell `key` into s->x, y, z; false if too many.
  bool Gather(uint64_t key, Scratch* s) const {
    s->x.clear();
    s->y.clear();
    s->z.clear();
    const uint64_t z = key & ((uint64_t{1} << width_[2]) - 1);
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        // Unsigned: adding -1 << shift wraps round to the cell below.
        const uint64_t row = key - z + (static_cast<uint64_t>(dx) << shift_x_) +
                             (static_cast<uint64_t>(dy) << shift_y_);
        const uint64_t first = row + z - 1, last = row + z + 1;
        auto it = std::lower_bound(sorted_.begin(), sorted_.end(), first);
        for (size_t i = it - sorted_.begin(); i < sorted_.size() && sorted_[i] <= last; ++i) {
          const Eigen::Vector3f& p = points_[order_[i]];
          s->x.push_back(p.x());
          s->y.push_back(p.y());
          s->z.push_back(p.z());
        }
        if (s->x.size() > kMaxCandidates) return false;
      }
    }
    return true;
  }

  const std::vector<Eigen::Vector3f>& points_;
  const int want_;
  double edge_ = 0, inv_ = 0;
  Eigen::Array3d origin_ = Eigen::Array3d::Zero();  // one cell below the lowest
  int width_[3] = {0, 0, 0};                        // bits of the cell index per axis
  int shift_x_ = 0, shift_y_ = 0;
  bool usable_ = false;
  std::vector<uint64_t> keys_;    // of each point
  std::vector<int> order_;        // the points by key
  std::vector<uint64_t> sorted_;  // their keys
};

std::string Bad(const std::string& field, double value, const std::string& rule) {
  return "CleanOptions: " + field + " must be " + rule + "; got " + std::to_string(value);
}

}  // namespace
}  // namespace internal

namespace {
// Normals with a widening radius: a neighbourhood is a line when its covariance's middle
// eigenvalue is under kLineRatio of the largest (a uniform disc's ratio is 1, a scan row's with
// millimetres of noise under 0.1); the radius then grows by kWidenStep.
constexpr float kLineRatio = 0.1f;
constexpr double kWidenStep = 1.5;
}  // namespace

struct CloudNeighbours::Impl {
  internal::Cloud::Ptr cloud;
  // Built on first use (Tree()), once, whichever thread asks: the outlier statistics build it as
  // one task beside their grid's.
  mutable std::once_flag built;
  mutable pcl::search::KdTree<pcl::PointXYZ>::Ptr tree;
  const pcl::search::KdTree<pcl::PointXYZ>::Ptr& Tree() const {
    std::call_once(built, [this] {
      // Unsorted neighbours: neither a covariance nor a mean needs them in order, and sorting
      // them is costly.
      tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>(/*sorted=*/false);
      if (!cloud->empty()) tree->setInputCloud(cloud);
    });
    return tree;
  }
};

CloudNeighbours::CloudNeighbours(std::vector<Eigen::Vector3f> points_C)
    : points_(std::move(points_C)), impl_(std::make_unique<Impl>()) {
  impl_->cloud = internal::ToPcl(points_);
}

CloudNeighbours::~CloudNeighbours() = default;

void CloudNeighbours::CheckIndices(const std::vector<int>& indices, const char* caller) const {
  const int n = static_cast<int>(points_.size());
  for (int i : indices) {
    if (i < 0 || i >= n) {
      throw std::invalid_argument(std::string("CloudNeighbours::") + caller + ": index " +
                                  std::to_string(i) + " is no point's (" + std::to_string(n) +
                                  " points)");
    }
  }
}

std::vector<Eigen::Vector3f> CloudNeighbours::Normals(const std::vector<int>& indices,
                                                      double radius, int k, int threads,
                                                      double max_radius) const {
  if (!std::isfinite(radius) || radius <= 0) {
    throw std::invalid_argument("CloudNeighbours::Normals: radius must be finite and > 0; got " +
                                std::to_string(radius));
  }
  if (k < 0 || k == 1 || k == 2) {
    throw std::invalid_argument(
        "CloudNeighbours::Normals: k must be 0 (use the radius) or >= 3; got " + std::to_string(k));
  }
  if (!(max_radius >= 0) || !std::isfinite(max_radius)) {
    throw std::invalid_argument(
        "CloudNeighbours::Normals: max_radius must be finite and >= 0; got " +
        std::to_string(max_radius));
  }
  CheckIndices(indices, "Normals");
  std::vector<Eigen::Vector3f> out(indices.size(), Eigen::Vector3f::Zero());
  // v as point p's unit normal facing the sensor origin; zero when v gives none.
  const auto facing_sensor = [](Eigen::Vector3f v, const Eigen::Vector3f& p) -> Eigen::Vector3f {
    if (!v.allFinite() || v.squaredNorm() < 0.5f) return Eigen::Vector3f::Zero();
    v.normalize();
    if (v.dot(-p) < 0) v = -v;
    return v;
  };
  const bool widen = k == 0 && max_radius > radius;
  // Contiguous chunks over the shared (read-only) tree.
  const int chunks = internal::Chunks(indices.size(), threads);
  model::ParallelFor(chunks, threads, [&](int c) {
    const size_t begin = indices.size() * c / chunks, end = indices.size() * (c + 1) / chunks;
    if (begin == end) return;
    if (widen) {
      // PCA as pcl::NormalEstimation does it (mean and covariance, then pcl::eigen33), with the
      // radius widened where the neighbours lie along a line or are too few.
      pcl::Indices found;
      std::vector<float> d2;
      for (size_t j = begin; j < end; ++j) {
        const pcl::PointXYZ& q = (*impl_->cloud)[indices[j]];
        for (double r = radius;; r = std::min(max_radius, r * kWidenStep)) {
          Eigen::Vector3f v = Eigen::Vector3f::Zero();
          bool line = true;
          if (impl_->Tree()->radiusSearch(q, r, found, d2) >= 3) {
            Eigen::Matrix3f cov;
            Eigen::Vector4f mean;
            if (pcl::computeMeanAndCovarianceMatrix(*impl_->cloud, found, cov, mean) >= 3) {
              Eigen::Matrix3f vectors;
              Eigen::Vector3f values;
              pcl::eigen33(cov, vectors, values);  // ascending
              line = !(values[1] >= kLineRatio * values[2]);
              v = vectors.col(0);
            }
          }
          if (!line || r >= max_radius) {
            out[j] = facing_sensor(v, points_[indices[j]]);
            break;
          }
        }
      }
      return;
    }
    // One NormalEstimation a chunk.
    pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
    ne.setInputCloud(impl_->cloud);
    ne.setIndices(std::make_shared<pcl::Indices>(indices.begin() + begin, indices.begin() + end));
    ne.setSearchMethod(impl_->Tree());  // its input is the cloud already: not rebuilt
    if (k > 0) {
      ne.setKSearch(k);
    } else {
      ne.setRadiusSearch(radius);
    }
    ne.setViewPoint(0.f, 0.f, 0.f);
    pcl::PointCloud<pcl::Normal> normals;
    ne.compute(normals);  // one per index, in order
    for (size_t j = begin; j < end; ++j) {
      // NormalEstimation already flips toward the viewpoint; facing_sensor repeats it so the
      // contract holds even if PCL's behaviour changes.
      out[j] = facing_sensor(normals[j - begin].getNormalVector3fMap(), points_[indices[j]]);
    }
  });
  return out;
}

std::vector<double> CloudNeighbours::MeanNeighbourDistances(
    const std::vector<int>& indices, int k, int threads,
    const std::function<void()>& beside) const {
  if (k < 1) {
    throw std::invalid_argument("CloudNeighbours::MeanNeighbourDistances: k must be >= 1; got " +
                                std::to_string(k));
  }
  CheckIndices(indices, "MeanNeighbourDistances");
  internal::Chunks(indices.size(), threads);  // throws for threads < 1
  std::vector<double> out(indices.size(), 0.0);
  if (points_.size() < 2 || indices.empty()) {
    if (beside) beside();
    return out;
  }
  const int want = std::min<int>(k + 1, static_cast<int>(points_.size()));  // the point itself too
  // By the tree: its `want` nearest, sorted by distance; the point itself left out wherever it
  // comes, the first k others summed in order.
  auto by_tree = [&](size_t j, pcl::Indices* found, std::vector<float>* d2) {
    const int got = impl_->Tree()->nearestKSearch((*impl_->cloud)[indices[j]], want, *found, *d2);
    double sum = 0;
    int others = 0;
    for (int q = 0; q < got; ++q) {
      if ((*found)[q] == indices[j]) continue;
      sum += std::sqrt(static_cast<double>((*d2)[q]));
      if (++others == k) break;
    }
    out[j] = others > 0 ? sum / others : 0.0;
  };
  const internal::KnnGrid grid(points_, want, threads);
  const std::vector<int> pos = grid.Group(indices);  // query positions, cell by cell
  const int chunks = internal::Chunks(pos.size(), threads);
  const std::vector<size_t> bounds = grid.Split(pos, indices, chunks);
  // Task 0 builds the tree (for the points the grid cannot settle, and for the normals that
  // follow) and runs `beside` while the others run the grid; then the tree's points.
  std::vector<std::vector<size_t>> unsettled(chunks);
  model::ParallelFor(chunks + 1, threads, [&](int task) {
    if (task == 0) {
      impl_->Tree();
      if (beside) beside();
      return;
    }
    const int c = task - 1;
    internal::KnnGrid::Scratch scratch;
    grid.ForEach(pos, indices, bounds[c], bounds[c + 1], &scratch,
                 [&](size_t j, const float* nearest) {
                   if (nearest == nullptr) return unsettled[c].push_back(j);
                   // The same distances as the tree's, ascending, the point's own 0 first: the
                   // others summed in the same order.
                   double sum = 0;
                   for (int q = 1; q < want; ++q) sum += std::sqrt(static_cast<double>(nearest[q]));
                   out[j] = sum / (want - 1);
                 });
  });
  std::vector<size_t> rest;
  for (const auto& u : unsettled) rest.insert(rest.end(), u.begin(), u.end());
  const int rest_chunks = internal::Chunks(rest.size(), threads);
  model::ParallelFor(rest_chunks, threads, [&](int c) {
    pcl::Indices found;
    std::vector<float> d2;
    for (size_t r = rest.size() * c / rest_chunks; r < rest.size() * (c + 1) / rest_chunks; ++r) {
      by_tree(rest[r], &found, &d2);
    }
  });
  return out;
}

bool CleanOptions::IsValid(std::string* error) const {
  using internal::Bad;
  std::string e;
  if (!std::isfinite(min_range) || min_range < 0) {
    e = Bad("min_range", min_range, "finite and >= 0");
  } else if (!std::isfinite(max_range) || max_range <= min_range) {
    e = Bad("max_range", max_range, "finite and > min_range (" + std::to_string(min_range) + ")");
  } else if (!std::isfinite(voxel_size) || voxel_size < 0) {
    e = Bad("voxel_size", voxel_size, "finite and >= 0 (0 skips the voxel grid)");
  } else if (outlier_mean_k < 0 || outlier_mean_k == 1) {
    e = Bad("outlier_mean_k", outlier_mean_k, "0 (skip) or >= 2");
  } else if (!std::isfinite(outlier_stddev) || outlier_stddev <= 0) {
    e = Bad("outlier_stddev", outlier_stddev, "finite and > 0");
  } else if (!std::isfinite(normal_radius) || normal_radius <= 0) {
    e = Bad("normal_radius", normal_radius, "finite and > 0");
  } else if (normal_k < 0 || normal_k == 1 || normal_k == 2) {
    e = Bad("normal_k", normal_k, "0 (use normal_radius) or >= 3");
  } else if (!std::isfinite(normal_max_radius) || normal_max_radius < 0) {
    e = Bad("normal_max_radius", normal_max_radius, "finite and >= 0");
  }
  if (e.empty()) return true;
  if (error != nullptr) *error = e;
  return false;
}

CleanResult CleanCloud(const PointCloud& cloud, const CleanOptions& options) {
  using internal::Cloud;
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);

  CleanResult r;
  r.input = cloud.size();
  auto empty_after = [&r](const std::string& step) {
    r.message = "empty after " + step + " (input " + std::to_string(r.input) + " points)";
    return r;
  };

  model::Stopwatch watch;
  // Crop by range from the sensor origin.
  std::vector<Eigen::Vector3f> kept;
  kept.reserve(cloud.size());
  const double min2 = options.min_range * options.min_range;
  const double max2 = options.max_range * options.max_range;
  for (const auto& p : cloud.points) {
    const double d2 = p.cast<double>().squaredNorm();
    if (p.allFinite() && d2 >= min2 && d2 <= max2) kept.push_back(p);
  }
  r.after_crop = kept.size();
  r.seconds_crop = watch.Lap();
  if (kept.empty())
    return empty_after("the range crop [" + std::to_string(options.min_range) + ", " +
                       std::to_string(options.max_range) + "] m");

  Cloud::Ptr current = internal::ToPcl(kept);
  if (options.voxel_size > 0) {
    auto voxels = std::make_shared<Cloud>();
    internal::VoxelFilter(current, options.voxel_size, voxels.get());
    current = voxels;
  }
  r.after_voxel = current->size();
  r.seconds_voxel = watch.Lap();

  if (options.outlier_mean_k > 0 && current->size() > static_cast<size_t>(options.outlier_mean_k)) {
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
    sor.setInputCloud(current);
    sor.setMeanK(options.outlier_mean_k);
    sor.setStddevMulThresh(options.outlier_stddev);
    auto inliers = std::make_shared<Cloud>();
    sor.filter(*inliers);
    current = inliers;
  }
  r.after_outliers = current->size();
  r.seconds_outliers = watch.Lap();
  if (current->empty()) return empty_after("outlier removal");

  std::vector<Eigen::Vector3f> points(current->size());
  for (size_t i = 0; i < current->size(); ++i) points[i] = (*current)[i].getVector3fMap();
  if (!options.estimate_normals) {
    r.cloud.points = std::move(points);
    r.message = std::to_string(r.input) + " points -> crop " + std::to_string(r.after_crop) +
                " -> voxel " + std::to_string(r.after_voxel) +
                (options.outlier_mean_k > 0 ? " -> outliers " + std::to_string(r.after_outliers)
                                            : std::string()) +
                " (normals not estimated)";
    return r;
  }
  std::vector<int> all(points.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  const std::vector<Eigen::Vector3f> normals = CloudNeighbours(points).Normals(
      all, options.normal_radius, options.normal_k, 1, options.normal_max_radius);
  r.cloud.points.reserve(points.size());
  r.cloud.normals.reserve(points.size());
  r.seconds_normals = watch.Lap();
  for (size_t i = 0; i < points.size(); ++i) {
    if (normals[i].isZero()) {
      ++r.without_normal;
      continue;
    }
    r.cloud.points.push_back(points[i]);
    r.cloud.normals.push_back(normals[i]);
  }
  if (r.cloud.empty()) return empty_after("normal estimation (no point had enough neighbours)");
  r.message = std::to_string(r.input) + " points -> crop " + std::to_string(r.after_crop) +
              " -> voxel " + std::to_string(r.after_voxel) + " -> outliers " +
              std::to_string(r.after_outliers) + " -> " + std::to_string(r.cloud.size()) +
              " with normals (" + std::to_string(r.without_normal) + " without)";
  return r;
}

}  // namespace perception
