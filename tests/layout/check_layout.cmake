# The source tree's rules, as a test (cmake -DSRC=<source dir> [-DCLANG_FORMAT=<path>] -P ...):
#  - the module dependencies of docs/architecture.md: the continuation toolkit (stability,
#    timedomain) never includes the CFD side (grid, flow, structure, coupling, flutter), and no
#    library module includes the app;
#  - no C++ file of the tree is over 400 lines (a longer one is split by theme);
#  - with CLANG_FORMAT, every C++ file of the tree is formatted as .clang-format says.
set(errors 0)

# Fails for every file of `files` with an include matching `regex`.
function(forbid_includes what regex)
  foreach(f IN LISTS ARGN)
    file(STRINGS ${f} bad REGEX "${regex}")
    if(bad)
      message(SEND_ERROR "${f}: ${what}: ${bad}")
      math(EXPR errors "${errors} + 1")
      set(errors ${errors} PARENT_SCOPE)
    endif()
  endforeach()
endfunction()

file(GLOB_RECURSE toolkit ${SRC}/src/stability/* ${SRC}/src/timedomain/* ${SRC}/include/aerohopf/stability/*
     ${SRC}/include/aerohopf/timedomain/*)
forbid_includes("the toolkit includes the CFD side" "#include \"aerohopf/(grid|flow|structure|coupling|flutter)/"
                ${toolkit})

file(GLOB_RECURSE library ${SRC}/include/aerohopf/* ${SRC}/src/core/* ${SRC}/src/grid/* ${SRC}/src/linalg/*
     ${SRC}/src/sundials/* ${SRC}/src/flow/* ${SRC}/src/structure/* ${SRC}/src/stability/* ${SRC}/src/timedomain/*
     ${SRC}/src/coupling/* ${SRC}/src/flutter/*)
forbid_includes("a library module includes the app"
                "#include \"(\\.\\./)*app/|#include \"(commands|case_tables|hopf_case)\\.hpp\"" ${library})

file(GLOB_RECURSE cxx ${SRC}/include/*.hpp ${SRC}/src/*.cpp ${SRC}/src/*.hpp ${SRC}/tests/*.cpp ${SRC}/tests/*.hpp
     ${SRC}/examples/*.cpp ${SRC}/bench/*.cpp ${SRC}/bench/*.hpp ${SRC}/fuzz/*.cpp ${SRC}/fuzz/*.hpp)
set(max_lines 400)
foreach(f IN LISTS cxx)
  file(READ ${f} text)
  string(REGEX MATCHALL "\n" newlines "${text}")
  list(LENGTH newlines n)
  if(n GREATER max_lines)
    message(SEND_ERROR "${f}: ${n} lines, over ${max_lines}: split it by theme")
    math(EXPR errors "${errors} + 1")
  endif()
endforeach()

if(CLANG_FORMAT)
  foreach(f IN LISTS cxx)
    execute_process(COMMAND ${CLANG_FORMAT} --dry-run -Werror --style=file ${f} RESULT_VARIABLE rc OUTPUT_QUIET
                    ERROR_VARIABLE out)
    if(NOT rc EQUAL 0)
      string(REGEX MATCH "[^\n]*" first "${out}")
      message(SEND_ERROR "${first} (run: clang-format -i ${f})")
      math(EXPR errors "${errors} + 1")
    endif()
  endforeach()
endif()

if(errors GREATER 0)
  message(FATAL_ERROR "${errors} file(s) break the source tree's rules")
endif()
