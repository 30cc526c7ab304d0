// The main of every benchmark binary: Google Benchmark's, after the same
// allocator settings as the server and relayctl, so that figures are what
// the programs see.
#include "benchmark/benchmark.h"
#include "core/common/allocator_tuning.h"

int main(int argc, char** argv) {
  relayplan::KeepFreedMemoryForReuse();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
