// The nodes that take part in the next arbitration, as a winner tree (a tournament) over
// node indices: each leaf holds a node's candidate as (arbitration key, node index), each
// inner entry the smaller of its two children, so the root is the winner. Changing one
// node's candidate walks from its leaf towards the root and stops where nothing changes:
// O(log n) at most, with no data-dependent choice between children (unlike a binary heap,
// whose sift-down compares both children at every level). Ties on the key go to the lower
// node index, which is the attach order. Storage grows only when nodes are attached.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

namespace vecusim::bus::detail {

class ArbitrationTree {
 public:
  static constexpr std::uint64_t none = UINT64_MAX;

  ArbitrationTree() { tree_.assign(2, none); }

  /// Room for `nodes` nodes; the candidates of the existing ones are kept.
  void resize(std::uint32_t nodes) {
    std::uint32_t leaves = 1;
    while (leaves < nodes) leaves *= 2;
    if (leaves == leaves_) return;
    std::vector<std::uint64_t> tree(2 * static_cast<std::size_t>(leaves), none);
    std::copy(tree_.begin() + leaves_, tree_.begin() + 2 * leaves_, tree.begin() + leaves);
    for (std::size_t i = leaves; i-- > 1;) tree[i] = std::min(tree[2 * i], tree[2 * i + 1]);
    tree_ = std::move(tree);
    leaves_ = leaves;
  }

  bool empty() const noexcept { return tree_[1] == none; }
  /// The winner's node index. Only when not empty.
  std::uint32_t top() const noexcept { return static_cast<std::uint32_t>(tree_[1] & node_mask); }
  bool contains(std::uint32_t node) const noexcept { return tree_[leaves_ + node] != none; }

  /// Enters the node with `key` or changes its key. `key` must fit 40 bits.
  void set(std::uint32_t node, std::uint64_t key) noexcept { update(node, (key << node_bits) | node); }
  void remove(std::uint32_t node) noexcept { update(node, none); }
  /// set() and remove() for the winner, top(): every entry on its path holds it, so the
  /// path changes all the way up and the walk needs no test for where it could stop.
  /// Only when not empty.
  void set_top(std::uint64_t key) noexcept {
    const std::uint32_t node = top();
    replace_path(node, (key << node_bits) | node);
  }
  void remove_top() noexcept { replace_path(top(), none); }

 private:
  static constexpr int node_bits = 24;
  static constexpr std::uint64_t node_mask = (std::uint64_t{1} << node_bits) - 1;

  void update(std::uint32_t node, std::uint64_t value) noexcept {
    std::size_t i = leaves_ + node;
    if (tree_[i] == value) return;
    tree_[i] = value;
    // The entry just written is carried up in a register: each level loads only the
    // sibling, whose address is known in advance, instead of reading back the store of
    // the level below.
    for (; i > 1; i >>= 1) {
      value = std::min(value, tree_[i ^ 1]);
      std::uint64_t& parent = tree_[i >> 1];
      if (parent == value) return;  // the ancestors do not change either
      parent = value;
    }
  }

  void replace_path(std::uint32_t node, std::uint64_t value) noexcept {
    std::size_t i = leaves_ + node;
    tree_[i] = value;
    for (; i > 1; i >>= 1) {
      value = std::min(value, tree_[i ^ 1]);
      tree_[i >> 1] = value;
    }
  }

  std::vector<std::uint64_t> tree_;  // [1] is the root, leaves at [leaves_, 2 leaves_)
  std::uint32_t leaves_ = 1;
};

}  // namespace vecusim::bus::detail
