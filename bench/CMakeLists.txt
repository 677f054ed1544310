# Benchmarks: run on demand (never as timed tests); each prints JSON to stdout.
add_executable(bench_flow bench_flow.cpp)
target_link_libraries(bench_flow PRIVATE aerohopf::aerohopf)
aerohopf_warnings(bench_flow)
add_executable(bench_coupling bench_coupling.cpp)
target_link_libraries(bench_coupling PRIVATE aerohopf::aerohopf)
aerohopf_warnings(bench_coupling)
