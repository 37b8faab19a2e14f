// Copyright 2026 The pomcpe Authors.
//
// .pomdp models in pomcpe-bench: parse time per classic file, and generative
// steps per second of file models (alias tables vs cumulative rows) beside
// the built-in Tiger, in a planner-like chain s <- Step(s, random a).next.
//
//   build/bin/pomcpe-bench --benchmark_filter='Pomdp' --benchmark_repetitions=5

#include <memory>
#include <string>

#include "benchmark/benchmark.h"
#include "domains/pomdp_file/file_model.h"
#include "domains/pomdp_file/pomdp.h"
#include "domains/registry.h"

namespace pomcpe {
namespace {

std::string ModelPath(const std::string& file) {
  return std::string(POMCPE_MODELS_DIR) + "/" + file;
}

std::string ReadAll(const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "rb");
  std::string text;
  if (f == nullptr) return text;
  char buffer[1 << 16];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), f)) > 0) text.append(buffer, n);
  std::fclose(f);
  return text;
}

void BM_PomdpParse(benchmark::State& state, const std::string& file) {
  const std::string text = ReadAll(ModelPath(file));
  for (auto _ : state) {
    absl::StatusOr<Pomdp> p = ParsePomdp(text, file);
    if (!p.ok()) state.SkipWithError(std::string(p.status().message()).c_str());
    benchmark::DoNotOptimize(p);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * text.size()));
}

void StepChain(benchmark::State& state, const Model& model) {
  Rng rng(1);
  State s = model.SampleInitialState(rng);
  const uint32_t actions = static_cast<uint32_t>(model.num_actions());
  double reward = 0;
  for (auto _ : state) {
    const StepResult r = model.Step(s, static_cast<int>(rng.Uniform(actions)), rng);
    reward += r.reward;
    s = r.terminal ? model.SampleInitialState(rng) : r.next;
  }
  benchmark::DoNotOptimize(reward);
  state.counters["steps/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_PomdpStep(benchmark::State& state, const std::string& file, RowSampling sampling) {
  absl::StatusOr<Pomdp> p = ReadPomdpFile(ModelPath(file));
  if (!p.ok()) {
    state.SkipWithError("cannot read the model");
    return;
  }
  FileModelOptions options;
  options.sampling = sampling;
  absl::StatusOr<std::unique_ptr<FileModel>> model = FileModel::Create(*std::move(p), options);
  StepChain(state, **model);
}

void BM_BuiltinTigerStep(benchmark::State& state) {
  absl::StatusOr<std::unique_ptr<Model>> model = MakeModel("tiger", "");
  StepChain(state, **model);
}

BENCHMARK(BM_BuiltinTigerStep);

const int kRegistered = [] {
  for (const char* file : {"tiger.95.pomdp", "4x3.95.pomdp", "network.pomdp", "mit.pomdp",
                           "hallway.pomdp", "hallway2.pomdp", "tagavoid.pomdp"}) {
    benchmark::RegisterBenchmark((std::string("BM_PomdpStep/alias/") + file).c_str(),
                                 BM_PomdpStep, std::string(file), RowSampling::kAlias);
    benchmark::RegisterBenchmark((std::string("BM_PomdpStep/cumulative/") + file).c_str(),
                                 BM_PomdpStep, std::string(file), RowSampling::kCumulative);
  }
  for (const char* file :
       {"tiger.95.pomdp", "tiger.aaai.pomdp", "4x3.95.pomdp", "shuttle.95.pomdp",
        "cheese.95.pomdp", "parr95.95.pomdp", "concert.pomdp", "network.pomdp", "mit.pomdp",
        "milos-aaai97.pomdp", "mini-hall2.pomdp", "paint.95.pomdp", "1d.noisy.pomdp",
        "web-ad.pomdp", "hallway.pomdp", "hallway2.pomdp", "tagavoid.pomdp"}) {
    benchmark::RegisterBenchmark((std::string("BM_PomdpParse/") + file).c_str(), BM_PomdpParse,
                                 std::string(file))
        ->Unit(benchmark::kMillisecond);
  }
  return 0;
}();

}  // namespace
}  // namespace pomcpe
