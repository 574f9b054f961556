// model::FillEmptyTree against OctoMap's own updateNode: the same tree, node for node.

#include "model/octree_fill.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace {

// The whole tree as OctoMap writes it with every node's log-odds (.ot), not just occupancy bits.
std::string Full(const octomap::OcTree& tree) {
  std::ostringstream os;
  tree.write(os);
  return os.str();
}

TEST(FillEmptyTreeTest, GivesTheTreeUpdateNodeGivesInAnyOrder) {
  // Free and occupied leaves in clusters (shared paths) and scattered (separate branches).
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> near(32700, 32830), far(0, 65535), coin(0, 3);
  std::vector<std::pair<octomap::OcTreeKey, float>> leaves;
  octomap::OcTree reference(0.005);
  std::vector<octomap::OcTreeKey> seen;
  for (int i = 0; i < 20000; ++i) {
    auto pick = [&] { return static_cast<octomap::key_type>(i % 10 == 0 ? far(rng) : near(rng)); };
    const octomap::OcTreeKey k(pick(), pick(), pick());
    seen.push_back(k);
  }
  std::sort(seen.begin(), seen.end(), [](const auto& a, const auto& b) {
    return std::lexicographical_compare(&a[0], &a[0] + 3, &b[0], &b[0] + 3);
  });
  seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
  std::shuffle(seen.begin(), seen.end(), rng);
  for (const auto& k : seen) {
    const bool occupied = coin(rng) == 0;
    leaves.emplace_back(k, occupied ? reference.getProbHitLog() : reference.getProbMissLog());
    reference.updateNode(k, occupied, /*lazy_eval=*/true);
  }
  // Solid blocks that prune: a free 16^3 (to one node at depth 12), an occupied 8^3, and a free
  // 8^3 with one occupied leaf (prunes around that leaf only); an occupied 8^3 whose updates
  // differ (equal once maximum-likelihood: prunes), a free 8^3 across block boundaries (prunes in
  // part), and a free 4^3 at the lowest keys (holding the first leaf of the walk).
  auto block = [&](int x0, int y0, int z0, int n, bool occupied, int odd, bool mixed = false) {
    for (int i = 0; i < n * n * n; ++i) {
      const octomap::OcTreeKey k(static_cast<octomap::key_type>(x0 + i % n),
                                 static_cast<octomap::key_type>(y0 + (i / n) % n),
                                 static_cast<octomap::key_type>(z0 + i / (n * n)));
      const bool occ = occupied != (i == odd);
      float v = occ ? reference.getProbHitLog() : reference.getProbMissLog();
      if (mixed && i % 3 == 0) v *= 2.5f;
      leaves.emplace_back(k, v);
      reference.updateNode(k, v, /*lazy_eval=*/true);
    }
  };
  block(40000, 40000, 40000, 16, false, -1);
  block(40016, 40000, 40000, 8, true, -1);
  block(40000, 40016, 40000, 8, false, 100);
  block(40032, 40000, 40000, 8, true, -1, /*mixed=*/true);
  block(40004, 40032, 40000, 8, false, -1);
  block(0, 0, 0, 4, false, -1);
  ASSERT_GT(leaves.size(), 15000u);
  octomap::OcTree filled(0.005), finished(0.005);
  model::FillEmptyTree(&filled, leaves);
  model::FillEmptyTree(&finished, leaves, false, model::FillFinish::kMaxLikelihoodPruned);
  EXPECT_EQ(filled.size(), reference.size());
  EXPECT_EQ(Full(filled), Full(reference));
  // And after the usual finishing steps, done by OctoMap or in the fill's pass.
  const size_t unpruned = reference.size();
  for (octomap::OcTree* t : {&reference, &filled}) {
    t->updateInnerOccupancy();
    t->toMaxLikelihood();
    t->prune();
  }
  EXPECT_LT(reference.size(), unpruned - 4000);  // the blocks pruned
  EXPECT_EQ(Full(filled), Full(reference));
  EXPECT_EQ(finished.size(), reference.size());
  EXPECT_EQ(Full(finished), Full(reference));
}

TEST(FillEmptyTreeTest, RefusesATreeWithNodesAndARepeatedKey) {
  octomap::OcTree tree(0.01);
  const octomap::OcTreeKey a(100, 200, 300), b(100, 200, 301);
  EXPECT_THROW(model::FillEmptyTree(&tree, {{a, 0.8f}, {b, 0.8f}, {a, -0.4f}}),
               std::invalid_argument);
  // Repeats allowed: the first update of each key counts.
  octomap::OcTree once(0.01), reference(0.01);
  model::FillEmptyTree(&once, {{a, 0.8f}, {b, -0.4f}, {a, -0.4f}}, /*once_each=*/true);
  reference.updateNode(a, 0.8f, true);
  reference.updateNode(b, -0.4f, true);
  EXPECT_EQ(Full(once), Full(reference));
  octomap::OcTree used(0.01);
  used.updateNode(a, true);
  EXPECT_THROW(model::FillEmptyTree(&used, {{b, 0.8f}}), std::invalid_argument);
  octomap::OcTree empty(0.01);
  model::FillEmptyTree(&empty, {});
  EXPECT_EQ(empty.size(), 0u);
}

}  // namespace
