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

namespace model {

/// The key's position in a depth-first walk of a tree of depth 16: the child index of every level
/// from the root (octomap::computeChildIdx), 3 bits each, the root's highest.
inline uint64_t MortonCode(const octomap::OcTreeKey& key) {
  uint64_t code = 0;
  for (int depth = 15; depth >= 0; --depth)
    code = (code << 3) | octomap::computeChildIdx(key, depth);
  return code;
}

/// Sets each of `leaves` (key, log-odds update) as tree->updateNode(key, update, lazy_eval=true)
/// sets a leaf it creates: the leaf's log-odds become the update, clamped. The tree must be empty
/// and the keys distinct, or with `once_each` given once for every distinct key (its first update
/// kept; use it when repeats carry the same update); throws std::invalid_argument otherwise. The
/// result is the same tree as those updateNode calls give in any order, inner nodes not updated
/// (call updateInnerOccupancy).
inline void FillEmptyTree(octomap::OcTree* tree,
                          std::vector<std::pair<octomap::OcTreeKey, float>> leaves,
                          bool once_each = false) {
  if (leaves.empty()) return;
  if (tree->getRoot() != nullptr)
    throw std::invalid_argument("FillEmptyTree: the tree is not empty");
  if (tree->getTreeDepth() != 16)
    throw std::invalid_argument("FillEmptyTree: tree depth is not 16");
  struct Coded {
    uint64_t first;          // the key's Morton code
    float second;            // its update
    size_t index;            // in `leaves`: the first of repeated keys is kept
    octomap::OcTreeKey key;  // the key itself
  };
  std::vector<Coded> coded(leaves.size());
  for (size_t i = 0; i < leaves.size(); ++i) {
    coded[i] = {MortonCode(leaves[i].first), leaves[i].second, i, leaves[i].first};
  }
  leaves.clear();
  leaves.shrink_to_fit();
  std::sort(coded.begin(), coded.end(), [](const Coded& a, const Coded& b) {
    return a.first != b.first ? a.first < b.first : a.index < b.index;
  });
  if (once_each) {
    coded.erase(std::unique(coded.begin(), coded.end(),
                            [](const auto& a, const auto& b) { return a.first == b.first; }),
                coded.end());
  }
  // The first leaf through updateNode (it makes the root); the others below the shared path.
  tree->updateNode(coded[0].key, coded[0].second, /*lazy_eval=*/true);
  octomap::OcTreeNode* path[17];  // path[d]: the node at depth d on the previous leaf's path
  path[0] = tree->getRoot();
  for (int d = 0; d < 16; ++d) {
    path[d + 1] =
        tree->getNodeChild(path[d], static_cast<unsigned>((coded[0].first >> (3 * (15 - d))) & 7));
  }
  for (size_t i = 1; i < coded.size(); ++i) {
    const uint64_t code = coded[i].first, diff = code ^ coded[i - 1].first;
    if (diff == 0) throw std::invalid_argument("FillEmptyTree: a key is given twice");
    // The first level (from the root) whose child index differs from the previous leaf's.
    const int highest = 63 - __builtin_clzll(diff);
    int d = 15 - highest / 3;
    for (; d < 16; ++d) {
      const unsigned child = static_cast<unsigned>((code >> (3 * (15 - d))) & 7);
      octomap::OcTreeNode* node = path[d];
      path[d + 1] = tree->nodeChildExists(node, child) ? tree->getNodeChild(node, child)
                                                       : tree->createNodeChild(node, child);
    }
    tree->updateNodeLogOdds(path[16], coded[i].second);
  }
}

}  // namespace model
