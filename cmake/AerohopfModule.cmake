# aerohopf_module(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# One library per module: namespace = folder = target (aerohopf_<name>, alias aerohopf::<name>).
function(aerohopf_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
  if(AEROHOPF_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# AEROHOPF_SANITIZE: ASan + UBSan on everything (unit tests under sanitizers, scripts/test).
# AEROHOPF_FUZZ (clang only): the same, plus libFuzzer's coverage instrumentation
# (-fsanitize=fuzzer-no-link) so the fuzz targets (fuzz/) are guided by coverage of library code;
# the unit tests built in such a tree run with it too (its callbacks are no-ops without libFuzzer).
# Executables linking these targets get the ASan/UBSan runtimes through the PUBLIC link options;
# the fuzz targets add -fsanitize=fuzzer themselves, which links libFuzzer's main.
# UBSan stops at the first report (-fno-sanitize-recover), except `alignment`, which is left
# recoverable only so that scripts/ubsan.supp can suppress Eigen 3.4.0's misaligned SSE load of a
# std::complex<float> (a suppressed check must be recoverable); UBSAN_OPTIONS=halt_on_error=1
# (scripts/test, scripts/fuzz) still stops at any other alignment report.
# AEROHOPF_UBSAN_SKIP: UBSan checks left out. By default the four that double the compile time of
# the Eigen-heavy sources (clang 14 -O1, src/structure/plate_fe.cpp: 17 s with ASan alone, 35 s
# with all of UBSan, 19 s without these four) and add least to ASan: object-size (ASan checks
# every access), null (ASan reports the dereference), alignment (harmless on x86, and Eigen's SSE
# code trips it) and pointer-overflow. Set it empty for every check.
set(AEROHOPF_UBSAN_SKIP "object-size,alignment,null,pointer-overflow" CACHE STRING
    "UBSan checks left out of AEROHOPF_SANITIZE / AEROHOPF_FUZZ builds (comma-separated; empty: none)")
set(AEROHOPF_SANITIZER_FLAGS -fno-omit-frame-pointer -fno-sanitize-recover=undefined -fsanitize-recover=alignment)
if(AEROHOPF_UBSAN_SKIP)
  list(APPEND AEROHOPF_SANITIZER_FLAGS -fno-sanitize=${AEROHOPF_UBSAN_SKIP})
endif()
function(aerohopf_sanitize target)
  if(AEROHOPF_FUZZ)
    target_compile_options(${target} PUBLIC -fsanitize=fuzzer-no-link,address,undefined ${AEROHOPF_SANITIZER_FLAGS})
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  elseif(AEROHOPF_SANITIZE)
    target_compile_options(${target} PUBLIC -fsanitize=address,undefined ${AEROHOPF_SANITIZER_FLAGS})
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  endif()
endfunction()

function(aerohopf_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target aerohopf_${name})
  add_library(${target} ${M_SOURCES})
  add_library(aerohopf::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME aerohopf_${name})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${M_PUBLIC_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  aerohopf_warnings(${target})
  aerohopf_sanitize(${target})
  install(TARGETS ${target} EXPORT aerohopfTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()
