# Benchmarks (Google Benchmark micro-benchmarks and scripts); results in RESULTS.md.
