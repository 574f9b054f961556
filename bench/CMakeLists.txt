# Google Benchmark programs; not part of pass/fail. Run e.g. build/bench/quality_bench.

add_executable(viz_bench viz_bench.cc)
target_link_libraries(viz_bench PRIVATE primgrasp_viz benchmark::benchmark)
