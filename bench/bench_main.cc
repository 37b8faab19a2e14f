// Copyright 2026 The pomcpe Authors.
//
// pomcpe-bench's main: Google Benchmark's, with the commit the binary was
// built from added to the context it prints (its own context already names
// the host, the date and the CPUs), so a saved --benchmark_out file says
// where its numbers came from.

#include "benchmark/benchmark.h"
#include "port/provenance.h"

int main(int argc, char** argv) {
  benchmark::AddCustomContext("commit", pomcpe::BuildCommit());
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
