// Copyright 2026 The pomcpe Authors.

#include "planner/search.h"

#include <utility>

#include "planner/root_parallel.h"
#include "planner/shared_tree.h"
#include "planner/tree_search.h"

namespace pomcpe {
namespace {

// The search of search_threads = 1: the first tree alone, on the caller's
// thread.
class OneTreeSearch final : public Search {
 public:
  explicit OneTreeSearch(std::unique_ptr<TreeSearch> tree) : Search(std::move(tree)) {}
  PlanResult Plan(const Budget& budget) override { return mutable_first().Plan(budget); }
};

// Seeds the other trees (or threads) of a restored search: distinct from
// the streams a new search derives, and from one restore to the next.
constexpr uint64_t kRestoreStreams = 0x7265'7374'6f72'6500ULL;  // "restore"

}  // namespace

Search::Search(std::unique_ptr<TreeSearch> first) : first_(std::move(first)) {}

Search::~Search() = default;

void Search::CommitAdvance(PendingAdvance pending) { first_->Commit(std::move(pending)); }

void Search::Restore(const ParticleCounts& particles, uint64_t memory, const Rng& rng,
                     uint64_t /*stream*/) {
  // Restart first: it asks the model, which may throw, before it changes
  // anything.
  first_->Restart(particles, memory);
  first_->Reseed(rng);
}

void Search::DropTrees() { first_->DropTree(); }

PlanResult Search::Statistics() const { return first_->Statistics(); }

MemoryReport Search::Memory() const { return first_->Memory(); }

int64_t Search::node_count() const { return first_->tree().belief_count(); }

absl::StatusOr<PendingAdvance> Search::PrepareAdvance(int action,
                                                      const Observation& observation) const {
  return first_->PrepareAdvance(action, observation);
}

RootCheckpoint Search::Checkpoint() const { return first_->Checkpoint(); }

BeliefSummary Search::Belief(int top_k) const { return first_->Belief(top_k); }

TreeView Search::Tree(const TreeQuery& query) const { return first_->Tree(query); }

bool Search::terminal() const { return first_->terminal(); }

int64_t Search::root_visits() const { return first_->root().visits; }

std::unique_ptr<Search> MakeSearch(const std::shared_ptr<const Model>& model,
                                   const PlannerOptions& options,
                                   const std::shared_ptr<const BeliefBound>& bound) {
  if (options.search_threads > 1 && options.parallel_search == ParallelSearch::kSharedTree) {
    return std::make_unique<SharedTreeSearch>(std::make_unique<TreeSearch>(model, options, bound),
                                              options.search_threads);
  }
  if (options.search_threads > 1) {
    return std::make_unique<RootParallelSearch>(model, options, bound, options.search_threads);
  }
  return std::make_unique<OneTreeSearch>(std::make_unique<TreeSearch>(model, options, bound));
}

uint64_t RestoredSeed(uint64_t seed, size_t helper, uint64_t stream) {
  return DeriveSeed(DeriveSeed(seed, helper + 1), kRestoreStreams ^ stream);
}

}  // namespace pomcpe
