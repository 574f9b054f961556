#pragma once
/// @file
/// How well a fitted scene matches the true one (`primgrasp eval`, docs/perception.md
/// "Evaluation"): objects matched by volume centroid, primitives within a matched object by
/// centre, then per primitive type the detection recall and precision, the type accuracy and the
/// centre, axis and size errors, as medians and 90th percentiles over many scenes.
///
/// Both scenes are in one frame (the sensor frame C for generated scenes), metres.

#include <limits>
#include <string>
#include <vector>

#include "model/primitive.h"
#include "model/scene.h"

namespace pipeline {

/// Settings of EvaluateFit. Metres.
struct MatchOptions {
  /// A fitted object matches a true one when their volume centroids (model::VolumeCentroid) are
  /// at most this far apart.
  double max_object_distance = 0.05;
  /// Within a matched object, a fitted primitive matches a true one when their centres (the
  /// origins of their frames P) are at most this far apart. The two main primitives (each
  /// object's first) are paired anyway when neither matched another.
  double max_primitive_distance = 0.04;

  /// False (with the field and the bad value in `error`, if not null) unless both distances are
  /// finite and > 0.
  bool IsValid(std::string* error) const;
};

/// One true primitive and the fitted primitive matched to it, if any.
struct TruePrimitiveOutcome {
  std::string object;     ///< The true object's name.
  std::string primitive;  ///< The true primitive's name.
  std::string type;       ///< "sphere", "cylinder", "cone" or "box".
  bool main = false;      ///< The object's first primitive.
  bool object_found = false;
  bool found = false;  ///< A fitted primitive is matched to it.
  std::string fitted_object, fitted_primitive, fitted_type;  ///< Empty unless found.
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  /// CenterError, AxisError, SizeError and HeightError of the match (NaN unless found, and for
  /// the last three unless the types agree and the measure applies).
  double center_error = kNaN;
  double axis_error = kNaN;
  double size_error = kNaN;
  double height_error = kNaN;
};

/// One fitted primitive, and whether it matched a true one.
struct FittedPrimitiveOutcome {
  std::string object, primitive, type;
  bool matched = false;
};

/// The matching of one fitted scene against its truth.
struct SceneEvaluation {
  /// Every true primitive of every true object, in scene order.
  std::vector<TruePrimitiveOutcome> truth;
  /// Every fitted primitive of every fitted object, in scene order.
  std::vector<FittedPrimitiveOutcome> fitted;
  /// (true object index, fitted object index) of each matched pair, in matching order.
  std::vector<std::pair<int, int>> object_matches;
  int true_objects = 0;
  int fitted_objects = 0;
};

/// Distance between the primitives' centres (the origins of their frames P), m.
double CenterError(const model::Primitive& truth, const model::Primitive& fitted);

/// The orientation error in radians, NaN when the types differ or for spheres. Cylinders: the
/// angle between the symmetry axes, sign-free (in [0, pi/2]). Cones: the angle between the
/// base-to-apex axes (in [0, pi]). Boxes: the smallest rotation angle between the true frame and
/// the fitted frame turned by any of the 24 axis permutations with signs (a box described along
/// other axes, with its sizes permuted, is the same box).
double AxisError(const model::Primitive& truth, const model::Primitive& fitted);

/// |fitted − true| / true of the radius (spheres, cylinders, cones) or the largest of the three
/// sides' relative errors (boxes, sides paired by the rotation AxisError chose). NaN when the
/// types differ.
double SizeError(const model::Primitive& truth, const model::Primitive& fitted);

/// |fitted − true| / true of the height (cylinders, cones); NaN otherwise.
double HeightError(const model::Primitive& truth, const model::Primitive& fitted);

/// Matches `fitted` against `truth` (objects only; obstacles are ignored). Objects: every pair
/// within max_object_distance, nearest first (ties: lower true index, then lower fitted index),
/// each object used once. Primitives of each matched pair: the same greedy rule on centre
/// distance within max_primitive_distance, then the two main primitives if both are still free.
/// Deterministic. Throws std::invalid_argument for invalid options.
SceneEvaluation EvaluateFit(const model::Scene& truth, const model::Scene& fitted,
                            const MatchOptions& options = {});

/// The median and 90th percentile of some values (linear interpolation between order
/// statistics); NaN when there are none.
struct Quantiles {
  int count = 0;
  double median = TruePrimitiveOutcome::kNaN;
  double p90 = TruePrimitiveOutcome::kNaN;
};
Quantiles ComputeQuantiles(std::vector<double> values);

/// Totals and error statistics of one primitive type (or of all objects) over many scenes.
struct TypeSummary {
  std::string type;
  int true_count = 0;      ///< True primitives of this type.
  int found = 0;           ///< ... matched to a fitted primitive.
  int type_correct = 0;    ///< ... matched to one of the same type.
  int fitted_count = 0;    ///< Fitted primitives of this type.
  int fitted_matched = 0;  ///< ... matched to a true primitive.
  Quantiles center_mm, axis_deg, size_percent, height_percent;
  double Recall() const;        ///< found / true_count (NaN when 0).
  double Precision() const;     ///< fitted_matched / fitted_count (NaN when 0).
  double TypeAccuracy() const;  ///< type_correct / found (NaN when 0).
};

/// The targets for one type: type accuracy >= 95%, median centre error <= 5 mm, median
/// axis error <= 3 deg (not for spheres), median radius (box: size) error <= 5%.
struct TargetCheck {
  std::string type;
  bool has_data = false;
  bool type_ok = false, center_ok = false, axis_ok = false, size_ok = false;
  bool Holds() const { return has_data && type_ok && center_ok && axis_ok && size_ok; }
};

struct EvalSummary {
  int scenes = 0;
  /// "sphere", "cylinder", "cone", "box", in that order.
  std::vector<TypeSummary> types;
  /// Objects: true_count / found (recall) and fitted_count / fitted_matched (precision).
  TypeSummary objects;
  std::vector<TargetCheck> targets;
};

/// Sums the evaluations of many scenes.
EvalSummary Summarize(const std::vector<SceneEvaluation>& scenes);

/// How the objects of one kind (a generator kind such as "lying_cone" or "mug") fared.
struct KindSummary {
  std::string kind;
  int objects = 0;            ///< True objects of this kind.
  int found = 0;              ///< ... matched to a fitted object.
  int main_type_correct = 0;  ///< ... whose main primitive was fitted with its true type.
  Quantiles center_mm;        ///< The main primitive's centre error over the found ones.
};

/// Per kind, in alphabetical order; kinds[s][k] is the kind of scene s's true object k (the
/// k-th true main primitive of scenes[s].truth). Throws std::invalid_argument when the counts
/// differ.
std::vector<KindSummary> SummarizeKinds(const std::vector<SceneEvaluation>& scenes,
                                        const std::vector<std::vector<std::string>>& kinds);

/// A row per kind: objects, found, main type right, main centre error.
std::string FormatKinds(const std::vector<KindSummary>& kinds);

/// The table (one row per type, then the objects) and the target lines, for people. No timing, so
/// the same scenes give the same text.
std::string FormatSummary(const EvalSummary& summary);

}  // namespace pipeline
