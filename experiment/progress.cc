// Copyright 2026 The pomcpe Authors.

#include "experiment/progress.h"

#include <unistd.h>

#include <cmath>
#include <utility>

#include "absl/strings/str_format.h"
#include "absl/time/clock.h"

namespace pomcpe {

ProgressBar::ProgressBar(std::string label, int total, std::FILE* out)
    : ProgressBar(std::move(label), total, out, isatty(fileno(out)) != 0) {}

ProgressBar::ProgressBar(std::string label, int total, std::FILE* out, bool terminal)
    : label_(std::move(label)), total_(total), out_(out), terminal_(terminal),
      start_(absl::Now()) {}

void ProgressBar::Finished(int done, const EpisodeResult& last) {
  sum_ += last.discounted;
  ++count_;
  if (!terminal_) return;
  constexpr int kWidth = 30;
  const int filled = total_ > 0 ? done * kWidth / total_ : kWidth;
  std::string bar(filled, '#');
  bar.resize(kWidth, '.');
  // The time left at the rate so far, to the second.
  const absl::Duration elapsed = absl::Now() - start_;
  const absl::Duration left =
      done > 0 ? absl::Seconds(std::round(absl::ToDoubleSeconds(elapsed) / done *
                                          (total_ - done)))
               : absl::ZeroDuration();
  // \033[K clears what a longer earlier line left on the right.
  std::fprintf(out_, "\r%s [%s] %d/%d  mean %.2f  ETA %s\033[K", label_.c_str(), bar.c_str(),
               done, total_, sum_ / count_, absl::FormatDuration(left).c_str());
  if (done == total_) std::fprintf(out_, "\n");
  std::fflush(out_);
}

}  // namespace pomcpe
