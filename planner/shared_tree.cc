// Copyright 2026 The pomcpe Authors.
//
// Tree parallelisation with one lock and virtual loss (Chaslot, Winands &
// van den Herik, "Parallel Monte-Carlo Tree Search", CG 2008: their "global
// mutex" variant): search_threads threads grow one tree. A thread holds the
// lock (a spin lock: it is held for less time than a sleeping waiter takes
// to wake) to select an action, to add the step's particle and POMCPe's sums
// and count the visit, and to back up; it releases it for each model step
// in the tree and for the rollout below it. Each visit is counted under the
// same hold as its particle, so that n_a = visits - unplaced (planner.h)
// holds whenever the lock is free. docs/performance.md measures this
// against root parallelisation: on this project's domains it loses.
//
// Virtual loss: on the way down, each action node on the path counts the
// simulation at once as a visit that returned L = Q(b,a) - virtual_loss * c;
// the backup replaces L by the real return, Q += (return - L) / N(b,a), which
// leaves Q exactly the mean of the real returns whatever visits other threads
// added meanwhile. Until then the other threads' UCB1 sees that action as
// visited and worse, and turns elsewhere.
//
// Unlike root parallelisation the result depends on how the threads
// interleave, so it differs from run to run even with a simulation budget.

#include "planner/shared_tree.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "planner/budget_loop.h"
#include "planner/search.h"
#include "planner/tree_search.h"
#include "port/worker_threads.h"

namespace pomcpe {

// The tree's lock. A simulation holds it for a few microseconds, far less
// than a futex sleep and wake-up cost: a waiter spins (and yields after a
// while, in case the holder lost its core). The one lock in the project that
// is not port/mutex.h's Mutex, whose every lock and unlock takes a
// std::mutex and may sleep; what it guards, the tree, is reached only
// through TreeSearch's phase functions, each called with it held.
class TreeLock {
 public:
  void lock() {
    for (int spins = 0; locked_.exchange(true, std::memory_order_acquire); ++spins) {
      while (locked_.load(std::memory_order_relaxed)) {
        if (++spins > 1000) {
          std::this_thread::yield();
          spins = 0;
        }
        __builtin_ia32_pause();
      }
    }
  }
  void unlock() { locked_.store(false, std::memory_order_release); }

 private:
  std::atomic<bool> locked_{false};
};

SharedTreeSearch::SharedTreeSearch(std::unique_ptr<TreeSearch> tree, int threads)
    : Search(std::move(tree)) {
  for (int i = 1; i < threads; ++i) {
    helpers_.emplace_back(DeriveSeed(first().options().seed, static_cast<uint64_t>(i)));
  }
}

void SharedTreeSearch::Restore(const ParticleCounts& particles, uint64_t memory, const Rng& rng,
                               uint64_t stream) {
  Search::Restore(particles, memory, rng, stream);
  for (size_t i = 0; i < helpers_.size(); ++i) {
    helpers_[i].rng = Rng(RestoredSeed(first().options().seed, i, stream));
  }
}

PlanResult SharedTreeSearch::Plan(const Budget& budget) {
  return mutable_first().WithEvaluator(
      [&](const auto& leaves) { return PlanWith(leaves, budget); });
}

template <typename Evaluator>
PlanResult SharedTreeSearch::PlanWith(const Evaluator& leaves, const Budget& budget) {
  TreeSearch& p = mutable_first();
  const std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  TreeLock tree_lock;
  // The simulations of a simulation budget go to whichever thread claims
  // them; the time limit, the deadline and the caller's hooks are this
  // thread's to watch (as in root_parallel.cc), and it stops the others.
  std::atomic<int64_t> claimed{0};
  auto claim = [&] {
    return budget.simulations <= 0 ||
           claimed.fetch_add(1, std::memory_order_relaxed) < budget.simulations;
  };
  std::atomic<bool> stop{false};
  const std::vector<State>& samples = p.root_samples();
  const uint32_t n = static_cast<uint32_t>(samples.size());

  // A thread whose model throws stops the others (WorkerThreads raises
  // `stop`); the exception goes on to the Planner once all have ended.
  WorkerThreads threads(&stop);
  for (SearchThread& helper : helpers_) {
    helper.simulations = helper.steps = 0;
    helper.max_depth = 0;
    helper.tree_full = false;
    SearchThread* const self = &helper;
    threads.Start([&, self, n] {
      SearchThread& helper = *self;
      typename Evaluator::Path path;
      while (!stop.load(std::memory_order_relaxed) &&
             !(budget.cancel != nullptr && budget.cancel->load(std::memory_order_relaxed)) &&
             claim()) {
        Simulate(leaves, path, samples[helper.rng.Uniform(n)], helper, tree_lock);
        ++helper.simulations;
      }
    });
  }

  SearchThread mine(0);
  mine.rng = p.rng();
  typename Evaluator::Path my_path;
  Budget counted_by_claims = budget;
  counted_by_claims.simulations = 0;
  PlanResult result;
  mine.simulations = RunWithinBudget(
      counted_by_claims, start,
      [&] {
        // `stop` is raised here only when another thread's model threw.
        if (stop.load(std::memory_order_relaxed) || !claim()) return false;
        Simulate(leaves, my_path, samples[mine.rng.Uniform(n)], mine, tree_lock);
        return true;
      },
      &result.stopped_early);
  stop.store(true, std::memory_order_relaxed);
  threads.Join();
  p.rng() = mine.rng;

  result.simulations = mine.simulations;
  result.model_steps = mine.steps;
  result.max_depth = mine.max_depth;
  result.tree_full = mine.tree_full;
  for (const SearchThread& helper : helpers_) {
    result.simulations += helper.simulations;
    result.model_steps += helper.steps;
    result.max_depth = std::max(result.max_depth, helper.max_depth);
    result.tree_full = result.tree_full || helper.tree_full;
  }
  result.elapsed = absl::FromChrono(std::chrono::steady_clock::now() - start);
  p.CollectStats(&result);
  return result;
}

template <typename Evaluator>
void SharedTreeSearch::Simulate(const Evaluator& leaves, typename Evaluator::Path& beliefs,
                                State s, SearchThread& thread, TreeLock& tree_lock) {
  TreeSearch& p = mutable_first();
  SearchTree& tree = p.mutable_tree();
  std::vector<SearchThread::Level>& path = thread.path;
  path.clear();
  std::unique_lock<TreeLock> lock(tree_lock);
  int32_t b = tree.root();
  int depth = 0;
  double gamma_pow = 1.0;
  double h = p.RootShapingEntropy();
  // Where the simulation leaves the tree, if it goes on below it.
  bool leaf = false;
  State leaf_state = s;
  uint64_t leaf_memory = 0;
  while (p.Continues(depth, gamma_pow)) {
    thread.max_depth = std::max(thread.max_depth, depth);
    if (tree.belief(b).first_action < 0) {  // expansion, then the leaf's value
      tree.Expand(b);
      ++tree.belief(b).visits;
      leaf = true;
      leaf_state = s;
      leaf_memory = tree.belief(b).memory;
      break;
    }
    // Selection, with the model's step outside the lock.
    const double hb = p.SelectionEntropy(b);
    const int a = p.SelectAction(leaves, beliefs, b, depth, hb, thread.rng);
    const int32_t an = tree.belief(b).first_action + a;
    const uint64_t memory = tree.belief(b).memory;
    lock.unlock();
    const TreeSearch::ModelStepResult stepped = p.ModelStep(s, memory, a, thread.rng, thread.steps);
    lock.lock();
    const TreeSearch::Attached at = p.Attach(an, stepped, h, &thread.tree_full);
    // The virtual loss: the visit counts now, as a return of `loss`.
    const double loss = tree.action(an).q - p.virtual_loss();
    p.CountVisit(b, an, loss);
    path.push_back({b, an, stepped.step.reward + at.shaping, hb, loss});

    if (stepped.step.terminal) break;
    leaves.Follow(beliefs, depth, a, stepped.step.observation);
    ++depth;
    gamma_pow *= p.gamma();
    if (at.child < 0) {  // the tree stops growing here: the value below it
      leaf = true;
      leaf_state = stepped.step.next;
      leaf_memory = stepped.child_memory;
      break;
    }
    s = stepped.step.next;
    b = at.child;
    h = at.h_child;
  }

  double future = 0.0;
  if (leaf && p.Continues(depth, gamma_pow)) {
    lock.unlock();
    future = leaves.Value(beliefs, depth, leaf_state, leaf_memory, gamma_pow, thread.rng,
                          thread.steps);
    lock.lock();
  }
  // Backup: each level's virtual return becomes the real one.
  double below = 0.0;
  for (auto level = path.rbegin(); level != path.rend(); ++level) {
    const double value = level->reward_and_shaping + p.gamma() * future;
    SearchTree::ActionNode& action = tree.action(level->an);
    action.q += (value - level->loss) / static_cast<double>(action.visits);
    below = p.FinishBackUp(level->b, level->an, below, level->hb);
    future = value;
  }
}

}  // namespace pomcpe
