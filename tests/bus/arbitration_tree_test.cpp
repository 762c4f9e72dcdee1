// The winner tree of the bus's arbitration against the plain definition: the winner is the
// node with the smallest key, ties to the smaller node index.
#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <random>

#include "vecusim/bus/detail/arbitration_tree.hpp"

namespace vecusim::bus::detail {
namespace {

// The winner by a scan over every node's key.
struct Model {
  std::map<std::uint32_t, std::uint64_t> keys;  // node -> key
  bool empty() const { return keys.empty(); }
  std::uint32_t top() const {
    auto best = keys.begin();
    for (auto i = keys.begin(); i != keys.end(); ++i)
      if (i->second < best->second) best = i;  // strict: an equal key keeps the smaller node
    return best->first;
  }
};

TEST(ArbitrationTree, EveryChangeGivesTheWinnerOfAScan) {
  for (std::uint32_t nodes : {1u, 2u, 3u, 8u, 13u, 128u}) {
    std::mt19937_64 random(nodes);
    ArbitrationTree tree;
    tree.resize(nodes);
    Model model;
    for (int step = 0; step < 20'000; ++step) {
      const std::uint32_t node = static_cast<std::uint32_t>(random() % nodes);
      // Few distinct keys, so that ties between nodes are common.
      const std::uint64_t key = random() % 6;
      switch (random() % 4) {
        case 0:
          tree.set(node, key);
          model.keys[node] = key;
          break;
        case 1:
          tree.remove(node);
          model.keys.erase(node);
          break;
        case 2:  // the winner sends and offers its next frame
          if (!model.empty()) {
            const std::uint32_t winner = model.top();
            tree.set_top(key);
            model.keys[winner] = key;
          }
          break;
        default:  // the winner sends and has nothing more
          if (!model.empty()) {
            model.keys.erase(model.top());
            tree.remove_top();
          }
          break;
      }
      ASSERT_EQ(tree.empty(), model.empty()) << nodes << " nodes, step " << step;
      if (!model.empty()) {
        ASSERT_EQ(tree.top(), model.top()) << nodes << " nodes, step " << step;
      }
      ASSERT_EQ(tree.contains(node), model.keys.count(node) == 1);
    }
  }
}

TEST(ArbitrationTree, GrowingKeepsTheCandidates) {
  ArbitrationTree tree;
  tree.resize(3);
  tree.set(2, 7);
  tree.set(0, 9);
  tree.resize(100);
  ASSERT_FALSE(tree.empty());
  EXPECT_EQ(tree.top(), 2u);
  tree.set(99, 7);  // the same key: the earlier node wins
  EXPECT_EQ(tree.top(), 2u);
  tree.remove_top();
  EXPECT_EQ(tree.top(), 99u);
  tree.remove_top();
  EXPECT_EQ(tree.top(), 0u);
  tree.remove_top();
  EXPECT_TRUE(tree.empty());
}

}  // namespace
}  // namespace vecusim::bus::detail
