# Google Benchmark binaries (each also a ctest smoke run)
