// PCL's templates that perception uses for pcl::PointXYZ, instantiated once, here, from PCL's
// headers (PCL_NO_PRECOMPILE), as PCL's own libraries instantiate them. The other files include
// PCL's headers as usual and link to these, so no program of the project loads libpcl_segmentation,
// libpcl_features, libpcl_filters, libpcl_search or libpcl_kdtree (docs/perception.md).

// The sample-consensus models and methods that SACSegmentation makes stay in
// libpcl_sample_consensus (it needs only libpcl_common): their headers come before
// PCL_NO_PRECOMPILE, so that their code is not compiled here. The order matters.
// clang-format off
#include <pcl/sample_consensus/lmeds.h>
#include <pcl/sample_consensus/mlesac.h>
#include <pcl/sample_consensus/msac.h>
#include <pcl/sample_consensus/prosac.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/rmsac.h>
#include <pcl/sample_consensus/rransac.h>
#include <pcl/sample_consensus/sac.h>
#include <pcl/sample_consensus/sac_model.h>
#include <pcl/sample_consensus/sac_model_circle.h>
#include <pcl/sample_consensus/sac_model_circle3d.h>
#include <pcl/sample_consensus/sac_model_cone.h>
#include <pcl/sample_consensus/sac_model_cylinder.h>
#include <pcl/sample_consensus/sac_model_ellipse3d.h>
#include <pcl/sample_consensus/sac_model_line.h>
#include <pcl/sample_consensus/sac_model_normal_parallel_plane.h>
#include <pcl/sample_consensus/sac_model_normal_plane.h>
#include <pcl/sample_consensus/sac_model_normal_sphere.h>
#include <pcl/sample_consensus/sac_model_parallel_line.h>
#include <pcl/sample_consensus/sac_model_parallel_plane.h>
#include <pcl/sample_consensus/sac_model_perpendicular_plane.h>
#include <pcl/sample_consensus/sac_model_plane.h>
#include <pcl/sample_consensus/sac_model_sphere.h>
#include <pcl/sample_consensus/sac_model_stick.h>

#define PCL_NO_PRECOMPILE
// Those headers brought pcl/search/search.h without its code.
#include <pcl/search/impl/search.hpp>

#include <pcl/features/normal_3d.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/search/organized.h>
#include <pcl/segmentation/sac_segmentation.h>
// clang-format on

template class pcl::KdTreeFLANN<pcl::PointXYZ>;
template class pcl::search::Search<pcl::PointXYZ>;
template class pcl::search::KdTree<pcl::PointXYZ>;
template class pcl::search::OrganizedNeighbor<pcl::PointXYZ>;
template class pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal>;
template class pcl::FilterIndices<pcl::PointXYZ>;
template class pcl::StatisticalOutlierRemoval<pcl::PointXYZ>;
template class pcl::VoxelGrid<pcl::PointXYZ>;
template class pcl::SACSegmentation<pcl::PointXYZ>;
template class pcl::SACSegmentationFromNormals<pcl::PointXYZ, pcl::Normal>;
