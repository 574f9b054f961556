// The fit on the generator's scene kinds that are not a camera looking down at a table from the
// origin (RunSyntheticEval, what `primgrasp eval --scenes` runs): the objects are found with the
// same options as a camera-frame tabletop, no flag needed.

#include <gtest/gtest.h>

#include <string>

#include "pipeline/synthetic_eval.h"

namespace pipeline {
namespace {

struct Expect {
  const char* scene;
  double min_recall, min_precision, min_type_accuracy;
};

// Seeds 1-4 of each kind; the bounds are what the fit reaches there (docs/results.md gives the
// held-out seeds' numbers).
TEST(SceneKindsFitTest, ObjectsAreFoundInEveryFrameWithAndWithoutATable) {
  for (const Expect& e : {Expect{"world_frame", 1.0, 1.0, 0.9}, Expect{"no_table", 1.0, 1.0, 0.75},
                          Expect{"laser", 0.85, 1.0, 0.85}, Expect{"floor", 0.8, 1.0, 0.85}}) {
    SCOPED_TRACE(e.scene);
    SyntheticEvalOptions o;
    o.count = 4;
    o.seed = 1;
    o.generator.scene = e.scene;
    o.threads = 2;
    const SyntheticEval eval = RunSyntheticEval(o);
    const TypeSummary& objects = eval.summary.objects;
    ASSERT_GT(objects.true_count, 0);
    EXPECT_GE(objects.Recall(), e.min_recall) << FormatSummary(eval.summary);
    EXPECT_GE(objects.Precision(), e.min_precision) << FormatSummary(eval.summary);
    int found = 0, correct = 0;
    for (const TypeSummary& t : eval.summary.types) found += t.found, correct += t.type_correct;
    ASSERT_GT(found, 0);
    EXPECT_GE(static_cast<double>(correct) / found, e.min_type_accuracy)
        << FormatSummary(eval.summary);
  }
}

}  // namespace
}  // namespace pipeline
