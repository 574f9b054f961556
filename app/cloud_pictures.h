#pragma once
// Pictures of a plan made from a recorded cloud, seen from the sensor (frame C, the cloud's own):
// the cloud with the fitted primitives over it (fit.png), and for each object its best grasps with
// the hand closed, over the cloud (<object>_best.png).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "hand/hand_model.h"
#include "model/scene.h"
#include "planning/planner.h"
#include "viz/image.h"

namespace app {

/// The cloud to draw: points p_C (m) in the sensor frame, one colour each.
struct CloudView {
  std::vector<Eigen::Vector3d> points_C;
  std::vector<viz::Color> colors;
};

/// A distinct colour for the i-th object (objects), cycling.
viz::Color ObjectColor(int i);

/// The cloud seen from the sensor, cropped to the fitted objects, with each object's primitives
/// drawn translucent in its colour and labelled. Writes a PNG to `path`.
void WriteFitPicture(const CloudView& cloud, const model::Scene& fitted, const std::string& path);

/// The best `top` grasps of one object, each a panel seen from the sensor with the hand closed on
/// the object's reconstructed mesh and the cloud around it, tiled into out_dir/<object>_best.png.
/// Returns the path, or "" when the plan has no grasp.
std::string WriteCloudGraspPictures(const CloudView& cloud, const model::SceneObject& object,
                                    const planning::GraspScene& scene,
                                    const planning::ObjectPlan& plan, const hand::HandModel& hand,
                                    int top, const std::string& out_dir);

}  // namespace app
