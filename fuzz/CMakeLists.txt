# libFuzzer targets (AEROHOPF_FUZZ=ON, clang): one executable per reader of user files. The
# libraries they link are compiled with -fsanitize=fuzzer-no-link,address,undefined
# (aerohopf_sanitize in cmake/AerohopfModule.cmake); scripts/fuzz builds and runs them.
#   cmake --build build/fuzz --target aerohopf_fuzz      # all targets, and only what they need
set(AEROHOPF_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)

add_custom_target(aerohopf_fuzz)

function(aerohopf_fuzz_target name)
  add_executable(${name} ${name}.cpp fuzz_common.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${AEROHOPF_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${AEROHOPF_FUZZ_FLAGS})
  aerohopf_warnings(${name})
  add_dependencies(aerohopf_fuzz ${name})
endfunction()

aerohopf_fuzz_target(fuzz_case_file aerohopf::core aerohopf::grid aerohopf::flow aerohopf::structure)
aerohopf_fuzz_target(fuzz_plot3d aerohopf::grid)
aerohopf_fuzz_target(fuzz_boundary_file aerohopf::grid)
aerohopf_fuzz_target(fuzz_mode_csv aerohopf::structure)
aerohopf_fuzz_target(fuzz_mode_tecplot aerohopf::structure)
# The trace checkpoint's reader (src/flutter/trace_checkpoint.cpp), compiled in here alone.
aerohopf_fuzz_target(fuzz_trace_checkpoint aerohopf::grid)
target_sources(fuzz_trace_checkpoint PRIVATE ${PROJECT_SOURCE_DIR}/src/flutter/trace_checkpoint.cpp)

# The flutter point's checkpoint reader (src/flutter/point_checkpoint.cpp), with the trace's identity checks.
aerohopf_fuzz_target(fuzz_hopf_checkpoint aerohopf::grid)
target_sources(fuzz_hopf_checkpoint PRIVATE ${PROJECT_SOURCE_DIR}/src/flutter/point_checkpoint.cpp
                                            ${PROJECT_SOURCE_DIR}/src/flutter/trace_checkpoint.cpp)

# The Plot3D and boundary-file seeds of fuzz/corpus/ (not part of aerohopf_fuzz; see make_seeds.cpp).
add_executable(fuzz_make_seeds make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE aerohopf::grid)
target_include_directories(fuzz_make_seeds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
aerohopf_warnings(fuzz_make_seeds)
