# Google Benchmark programs; not part of pass/fail. Run e.g. build/bench/quality_bench.
