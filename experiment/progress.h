// Copyright 2026 The pomcpe Authors.
//
// The one-line progress of a run of episodes, for a person at a terminal:
// episodes done, the mean discounted return so far and an estimate of the
// time left, redrawn after each episode. Nothing at all when the output is
// not a terminal, so that piped or logged output holds only the results.
// Thread-compatible: the runner calls it serialised.

#ifndef POMCPE_EXPERIMENT_PROGRESS_H_
#define POMCPE_EXPERIMENT_PROGRESS_H_

#include <cstdio>
#include <string>

#include "absl/time/time.h"
#include "experiment/runner.h"

namespace pomcpe {

class ProgressBar {
 public:
  // Draws on `out` (stderr) when `terminal`, by default when `out` is one.
  ProgressBar(std::string label, int total, std::FILE* out = stderr);
  ProgressBar(std::string label, int total, std::FILE* out, bool terminal);

  // `done` episodes have finished, `last` the latest.
  void Finished(int done, const EpisodeResult& last);

 private:
  const std::string label_;
  const int total_;
  std::FILE* const out_;
  const bool terminal_;
  const absl::Time start_;
  double sum_ = 0;
  int count_ = 0;
};

}  // namespace pomcpe

#endif  // POMCPE_EXPERIMENT_PROGRESS_H_
