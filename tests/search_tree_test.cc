// Copyright 2026 The pomcpe Authors.
//
// planner/search_tree.h on trees built by hand and by random walks: what
// SetRoot keeps, frees and hands back to Expand.

#include "planner/search_tree.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <utility>
#include <vector>

#include "gtest/gtest.h"
#include "pomcpe/model.h"

namespace pomcpe {
namespace {

StepResult Observed(int observation, State next) {
  StepResult step{};
  step.observation = observation;
  step.next = next;
  return step;
}

// The child of `b`'s action `a` for `observation`, added with one particle
// of `next`.
int32_t AddChild(SearchTree& tree, int32_t b, int a, int observation, State next) {
  bool full = false;
  const int32_t an = tree.belief(b).first_action + a;
  ++tree.action(an).visits;
  return tree.AddToChild(an, Observed(observation, next), /*child_memory=*/0,
                         /*max_nodes=*/0, &full);
}

TEST(SearchTree, SetRootKeepsTheChildsSubtreeWithItsStatistics) {
  SearchTree tree(/*num_actions=*/2, /*entropy=*/true);
  tree.Expand(tree.root());
  const int32_t kept = AddChild(tree, tree.root(), 0, /*observation=*/0, 10);
  const int32_t other = AddChild(tree, tree.root(), 0, /*observation=*/1, 11);
  AddChild(tree, tree.root(), 1, /*observation=*/0, 12);
  tree.Expand(other);
  tree.Expand(kept);
  const int32_t g0 = AddChild(tree, kept, 1, /*observation=*/0, 20);
  AddChild(tree, kept, 1, /*observation=*/0, 21);  // the same child, a second state
  const int32_t g1 = AddChild(tree, kept, 1, /*observation=*/1, 22);
  tree.Expand(g1);
  const int32_t kept_action = tree.belief(kept).first_action + 1;
  tree.action(kept_action).q = 3.5;
  tree.entropy_of(kept_action).max_dh = 0.25;
  tree.belief(g0).visits = 7;
  ASSERT_EQ(tree.belief_count(), 6);
  ASSERT_EQ(tree.action_count(), 4 * 2);

  ParticleCounts root_particles;
  root_particles.AddMany(10, 5);
  tree.SetRoot(kept, root_particles, /*memory=*/9);

  EXPECT_EQ(tree.root(), 0);
  EXPECT_EQ(tree.belief_count(), 3);       // the kept node and its two children
  EXPECT_EQ(tree.action_count(), 2 * 2);   // it and g1 are expanded
  const SearchTree::BeliefNode& root = tree.belief(tree.root());
  EXPECT_EQ(root.particles.total(), 5);
  EXPECT_EQ(root.memory, 9u);
  EXPECT_EQ(tree.action(root.first_action).first_child, -1);
  const SearchTree::ActionNode& a1 = tree.action(root.first_action + 1);
  EXPECT_EQ(a1.q, 3.5);
  EXPECT_EQ(a1.visits, 3);
  EXPECT_EQ(tree.entropy_of(root.first_action + 1).max_dh, 0.25);
  std::map<int, const SearchTree::BeliefNode*> children;
  for (int32_t c = a1.first_child; c >= 0; c = tree.belief(c).next_sibling) {
    children[tree.belief(c).observation] = &tree.belief(c);
  }
  ASSERT_EQ(children.size(), 2u);
  EXPECT_EQ(children[0]->particles.total(), 2);
  EXPECT_EQ(children[0]->visits, 7);
  EXPECT_EQ(children[0]->first_action, -1);
  EXPECT_EQ(children[1]->particles.total(), 1);
  EXPECT_GE(children[1]->first_action, 0);
  // The root's sums were recomputed from its children: 2 particles of two
  // states and 1 of one.
  EXPECT_DOUBLE_EQ(tree.entropy_of(root.first_action + 1).sum_nh, 2 * std::log(2.0));
}

TEST(SearchTree, ExpandAfterSetRootReusesTheDiscardedRunsReset) {
  SearchTree tree(/*num_actions=*/3, /*entropy=*/true);
  tree.Expand(tree.root());
  const int32_t kept = AddChild(tree, tree.root(), 0, 0, 1);
  const int32_t dropped = AddChild(tree, tree.root(), 1, 0, 2);
  tree.Expand(dropped);
  AddChild(tree, dropped, 2, 0, 3);
  const std::set<int32_t> freed = {tree.belief(tree.root()).first_action,
                                   tree.belief(dropped).first_action};
  for (int32_t run : freed) {
    for (int i = 0; i < 3; ++i) {
      tree.action(run + i).q = -4;
      tree.action(run + i).explore = 0.5;
      tree.action(run + i).unplaced = 2;
      tree.entropy_of(run + i).sum_nh = 1.5;
      tree.entropy_of(run + i).max_dh = 0.5;
    }
  }
  const size_t storage = tree.Measure().action_storage_bytes;

  ParticleCounts particles;
  particles.AddMany(1, 1);
  tree.SetRoot(kept, particles, 0);  // the old root and `dropped` are freed
  ASSERT_EQ(tree.belief_count(), 1);
  EXPECT_EQ(tree.action_count(), 3);  // the new root, expanded by SetRoot
  const int32_t leaf = AddChild(tree, tree.root(), 0, 0, 1);
  tree.Expand(leaf);

  // The root and `leaf` took the two freed runs: the arrays did not grow,
  // and each run starts at the defaults.
  EXPECT_EQ(tree.action_count(), 6);
  EXPECT_EQ(tree.Measure().action_storage_bytes, storage);
  EXPECT_EQ((std::set<int32_t>{tree.belief(tree.root()).first_action,
                               tree.belief(leaf).first_action}),
            freed);
  for (int32_t b : {tree.root(), leaf}) {
    const int32_t first = tree.belief(b).first_action;
    for (int i = 0; i < 3; ++i) {
      const bool path = b == tree.root() && i == 0;  // AddChild's visit to `leaf`
      const SearchTree::ActionNode& a = tree.action(first + i);
      EXPECT_EQ(a.q, 0.0);
      EXPECT_EQ(a.explore, 0.0);
      EXPECT_EQ(a.visits, path ? 1 : 0);
      EXPECT_EQ(a.unplaced, 0);
      EXPECT_EQ(a.first_child, path ? leaf : -1);
      EXPECT_EQ(tree.entropy_of(first + i).sum_nh, 0.0);
      EXPECT_EQ(tree.entropy_of(first + i).max_dh, 0.0);
    }
  }
}

// A plain tree of the same walks, to compare the arena tree with.
struct Reference {
  bool expanded = false;
  int64_t visits = 0;
  int64_t particles = 0;
  std::vector<int64_t> action_visits;
  std::map<std::pair<int, int>, std::unique_ptr<Reference>> children;
};

void ExpectSame(const SearchTree& tree, int32_t b, const Reference& ref, int num_actions,
                std::set<int32_t>* runs, int* expanded) {
  const SearchTree::BeliefNode& node = tree.belief(b);
  ASSERT_EQ(node.first_action >= 0, ref.expanded);
  EXPECT_EQ(node.visits, ref.visits);
  if (!ref.expanded) return;
  EXPECT_TRUE(runs->insert(node.first_action).second) << "two nodes share a run";
  ++*expanded;
  size_t children = 0;
  for (int a = 0; a < num_actions; ++a) {
    const SearchTree::ActionNode& an = tree.action(node.first_action + a);
    EXPECT_EQ(an.visits, ref.action_visits[static_cast<size_t>(a)]);
    for (int32_t c = an.first_child; c >= 0; c = tree.belief(c).next_sibling) {
      const auto it = ref.children.find({a, tree.belief(c).observation});
      ASSERT_NE(it, ref.children.end());
      EXPECT_EQ(tree.belief(c).particles.total(), it->second->particles);
      ExpectSame(tree, c, *it->second, num_actions, runs, expanded);
      ++children;
    }
  }
  EXPECT_EQ(children, ref.children.size());
}

// Walks that mostly take action 0 and see observation 0, and real steps
// along (0, 0) most of the time, so that most of each tree is kept, as in a
// search whose best action has most of the visits.
int Biased(Rng& rng, int n) {
  return rng.Uniform(10) < 7 ? 0 : static_cast<int>(rng.Uniform(static_cast<uint32_t>(n)));
}

TEST(SearchTree, RandomWalksAndRootMovesMatchAPlainTree) {
  constexpr int kActions = 3, kObservations = 3;
  SearchTree tree(kActions, /*entropy=*/true);
  auto ref = std::make_unique<Reference>();
  Rng rng(5);
  int64_t peak_actions = 0;
  for (int round = 0; round < 20; ++round) {
    for (int walk = 0; walk < 2000; ++walk) {
      int32_t b = tree.root();
      Reference* r = ref.get();
      while (true) {
        ++tree.belief(b).visits;
        ++r->visits;
        if (!r->expanded) {
          tree.Expand(b);
          r->expanded = true;
          r->action_visits.assign(kActions, 0);
          break;
        }
        const int a = Biased(rng, kActions);
        const int o = Biased(rng, kObservations);
        ++r->action_visits[static_cast<size_t>(a)];
        b = AddChild(tree, b, a, o, static_cast<State>(rng.Uniform(4)));
        std::unique_ptr<Reference>& child = r->children[{a, o}];
        if (child == nullptr) child = std::make_unique<Reference>();
        r = child.get();
        ++r->particles;
      }
    }
    std::set<int32_t> runs;
    int expanded = 0;
    ExpectSame(tree, tree.root(), *ref, kActions, &runs, &expanded);
    ASSERT_EQ(tree.action_count(), int64_t{expanded} * kActions);
    peak_actions = std::max(peak_actions, tree.action_count());

    // A real step to a child of the root.
    const std::pair<int, int> key = {Biased(rng, kActions), Biased(rng, kObservations)};
    if (ref->children.count(key) == 0) continue;
    const int32_t child = tree.FindChild(
        tree.action(tree.belief(tree.root()).first_action + key.first), key.second);
    ASSERT_GE(child, 0);
    const ParticleCounts particles = tree.belief(child).particles;
    std::unique_ptr<Reference> next = std::move(ref->children[key]);
    ref = std::move(next);
    tree.SetRoot(child, particles, 0);
    if (!ref->expanded) {  // SetRoot expands a leaf root
      ref->expanded = true;
      ref->action_visits.assign(kActions, 0);
    }
  }
  // The action arrays never held more than the largest tree's nodes, plus
  // at most one block (1 024) not yet filled and the runs skipped at block
  // ends: freed runs were reused rather than copied into a second array.
  ASSERT_GT(peak_actions, 8 * 1024);
  const size_t per_action = sizeof(SearchTree::ActionNode) + sizeof(SearchTree::ActionEntropy);
  EXPECT_LE(tree.Measure().action_storage_bytes,
            static_cast<size_t>(peak_actions + 2 * 1024) * per_action);
}

}  // namespace
}  // namespace pomcpe
