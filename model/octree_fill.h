#pragma once
/// @file
/// Filling an empty OctoMap tree with many new leaves at once. Header-only, for the .cc files of
/// perception/ (the scene's octree) and planning/ (the obstacle voxels FCL collides with) that
/// build OctoMap trees; model itself does not use OctoMap.
///
/// octomap::OcTree::updateNode searches the tree from the root for its key, then descends from the
/// root again to create or update the leaf: two 16-level descents per key. Leaves given in depth-
/// first (Morton) order share their path from the root with the previous leaf, so each needs only
/// the levels below where its path leaves the previous one.

#include <octomap/OcTree.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include "model/radix_sort.h"

namespace model {

/// The key's position in a depth-first walk of a tree of depth 16: the child index of every level
/// from the root (octomap::computeChildIdx), 3 bits each, the root's highest.
inline uint64_t MortonCode(const octomap::OcTreeKey& key) {
  uint64_t code = 0;
  for (int depth = 15; depth >= 0; --depth)
    code = (code << 3) | octomap::computeChildIdx(key, depth);
  return code;
}

/// What FillEmptyTree leaves the inner nodes as.
enum class FillFinish {
  kLeavesOnly,  ///< Inner nodes not updated (call updateInnerOccupancy and the rest).
  /// As tree->updateInnerOccupancy(); tree->toMaxLikelihood(); tree->prune(); leave them, in the
  /// same pass: each node is finished when the walk leaves it, where OctoMap's three calls walk
  /// the whole tree once per level each.
  kMaxLikelihoodPruned,
};

/// Sets each of `leaves` (key, log-odds update) as tree->updateNode(key, update, lazy_eval=true)
/// sets a leaf it creates: the leaf's log-odds become the update, clamped. The tree must be empty
/// and the keys distinct, or with `once_each` given once for every distinct key (its first update
/// kept; use it when repeats carry the same update); throws std::invalid_argument otherwise. The
/// result is the same tree as those updateNode calls give in any order, then `finish`ed.
inline void FillEmptyTree(octomap::OcTree* tree,
                          std::vector<std::pair<octomap::OcTreeKey, float>> leaves,
                          bool once_each = false, FillFinish finish = FillFinish::kLeavesOnly) {
  if (leaves.empty()) return;
  if (tree->getRoot() != nullptr)
    throw std::invalid_argument("FillEmptyTree: the tree is not empty");
  if (tree->getTreeDepth() != 16)
    throw std::invalid_argument("FillEmptyTree: tree depth is not 16");
  struct Coded {
    uint64_t first;          // the key's Morton code
    float second;            // its update
    octomap::OcTreeKey key;  // the key itself
  };
  // In the order given, so that the stable sort keeps the first of repeated keys first.
  std::vector<Coded> coded(leaves.size());
  for (size_t i = 0; i < leaves.size(); ++i) {
    coded[i] = {MortonCode(leaves[i].first), leaves[i].second, leaves[i].first};
  }
  leaves.clear();
  leaves.shrink_to_fit();
  StableSortByCode(&coded);
  if (once_each) {
    coded.erase(std::unique(coded.begin(), coded.end(),
                            [](const auto& a, const auto& b) { return a.first == b.first; }),
                coded.end());
  }
  const bool pruned = finish == FillFinish::kMaxLikelihoodPruned;
  // A node the walk has left for good: its children are finished, so it takes their largest
  // log-odds (updateInnerOccupancy), which is already a maximum-likelihood value
  // (toMaxLikelihood: the largest of values mapped by a non-decreasing step), and is pruned when
  // its eight children are equal leaves (prune, which leaves the root alone). A leaf (at depth
  // 16, or a block made one below) takes its maximum-likelihood value.
  auto done = [&](octomap::OcTreeNode* node, int depth) {
    if (!pruned) return;
    if (depth == 16 || !tree->nodeHasChildren(node)) {
      tree->nodeToMaxLikelihood(node);
      return;
    }
    float most = -1e6f;  // as OcTreeNode::getMaxChildLogOdds starts
    for (unsigned c = 0; c < 8; ++c) {
      if (tree->nodeChildExists(node, c))
        most = std::max(most, tree->getNodeChild(node, c)->getLogOdds());
    }
    node->setLogOdds(most);
    if (depth > 0) tree->pruneNode(node);
  };
  // When pruned: how many of the first i leaves are occupied once maximum-likelihood (their
  // clamped update at or above the occupancy threshold), so that a block of 8^k consecutive
  // codes whose leaves would all prune to one is made that one leaf at once, not 8^k leaves
  // and their inner nodes pruned away again.
  std::vector<uint32_t> occupied_before;
  if (pruned) {
    occupied_before.resize(coded.size() + 1, 0);
    const float lo = tree->getClampingThresMinLog(), hi = tree->getClampingThresMaxLog();
    const float occ = tree->getOccupancyThresLog();
    for (size_t i = 0; i < coded.size(); ++i) {
      const float v = std::min(std::max(0.0f + coded[i].second, lo), hi);
      occupied_before[i + 1] = occupied_before[i] + (v >= occ ? 1 : 0);
    }
  }
  // The depth of the largest block starting at leaf i that would prune to one node (16: none):
  // its codes aligned and consecutive, its leaves all occupied or all free. Never the root.
  auto block_depth = [&](size_t i) {
    int depth = 16;
    if (!pruned) return depth;
    const uint64_t code = coded[i].first;
    for (int d = 15; d >= 1; --d) {
      const uint64_t size = uint64_t{1} << (3 * (16 - d));
      if ((code & (size - 1)) != 0 || i + size > coded.size()) break;
      if (coded[i + size - 1].first != code + size - 1) break;
      const uint32_t occ = occupied_before[i + size] - occupied_before[i];
      if (occ != 0 && occ != size) break;
      depth = d;
    }
    return depth;
  };
  // The first leaf through updateNode (it makes the root); the others below the shared path.
  tree->updateNode(coded[0].key, coded[0].second, /*lazy_eval=*/true);
  octomap::OcTreeNode* path[17];  // path[d]: the node at depth d on the previous leaf's path
  path[0] = tree->getRoot();
  for (int d = 0; d < 16; ++d) {
    path[d + 1] =
        tree->getNodeChild(path[d], static_cast<unsigned>((coded[0].first >> (3 * (15 - d))) & 7));
  }
  int leaf_depth = 16;  // of the previous leaf
  for (size_t i = 1; i < coded.size();) {
    const uint64_t code = coded[i].first, diff = code ^ coded[i - 1].first;
    if (diff == 0) throw std::invalid_argument("FillEmptyTree: a key is given twice");
    // The first level (from the root) whose child index differs from the previous leaf's.
    const int highest = 63 - __builtin_clzll(diff);
    int d = 15 - highest / 3;
    for (int k = leaf_depth; k > d; --k) done(path[k], k);  // the previous leaf's, below path[d]
    leaf_depth = block_depth(i);
    for (; d < leaf_depth; ++d) {
      const unsigned child = static_cast<unsigned>((code >> (3 * (15 - d))) & 7);
      octomap::OcTreeNode* node = path[d];
      path[d + 1] = tree->nodeChildExists(node, child) ? tree->getNodeChild(node, child)
                                                       : tree->createNodeChild(node, child);
    }
    tree->updateNodeLogOdds(path[leaf_depth], coded[i].second);
    i += size_t{1} << (3 * (16 - leaf_depth));
  }
  for (int k = leaf_depth; k >= 0; --k) done(path[k], k);
}

}  // namespace model
