# Build facts for `twintrace --version` and the bench JSON's context block, written at configure
# time to <build>/generated/build_info.h: version (project()), build type, compiler, ISA (native or
# portable, with the -march the compiler uses), and, through generated/git_commit.h, the git commit
# at build time (short hash; from cmake/commit.txt in a `git archive` tarball; else "unknown").
find_package(Git QUIET)
# The commit is not a configure-time fact: generated/git_commit.h is rewritten on every build
# when HEAD moved (cmake/git_commit.cmake; build_info.h includes it).
set(_tt_commit_args -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${PROJECT_BINARY_DIR}/generated/git_commit.h
    -DGIT=${GIT_EXECUTABLE})
execute_process(COMMAND ${CMAKE_COMMAND} ${_tt_commit_args} -P ${CMAKE_CURRENT_LIST_DIR}/git_commit.cmake)
add_custom_target(tt_git_commit
  COMMAND ${CMAKE_COMMAND} ${_tt_commit_args} -P ${CMAKE_CURRENT_LIST_DIR}/git_commit.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/git_commit.h
  COMMENT "" VERBATIM)
# The targets whose sources include build_info.h wait for it; deferred to the end of the top
# folder, where they exist.
function(_tt_git_commit_dependencies)
  foreach(_t tt_bench twintrace)
    if(TARGET ${_t})
      add_dependencies(${_t} tt_git_commit)
    endif()
  endforeach()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL _tt_git_commit_dependencies)

if(TWINTRACE_NATIVE)
  set(TT_ISA_KIND "native")
  set(_tt_march_flag -march=native)
else()
  set(TT_ISA_KIND "portable")
  set(_tt_march_flag "")
endif()
# What -march the compiler really targets (gcc and clang print it with -Q --help=target).
set(TT_MARCH "unknown")
execute_process(COMMAND ${CMAKE_CXX_COMPILER} ${_tt_march_flag} -Q --help=target
  OUTPUT_VARIABLE _tt_target ERROR_QUIET RESULT_VARIABLE _tt_target_rc)
if(_tt_target_rc EQUAL 0 AND _tt_target MATCHES "-march=[ \t]+([^ \t\n]+)")
  set(TT_MARCH "${CMAKE_MATCH_1}")
endif()

string(TOUPPER "${CMAKE_BUILD_TYPE}" _tt_bt)
set(TT_CXX_FLAGS "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_tt_bt}} -ffp-contract=off ${_tt_march_flag}")
string(STRIP "${TT_CXX_FLAGS}" TT_CXX_FLAGS)
set(TT_BUILD_TYPE "${CMAKE_BUILD_TYPE}")
set(TT_COMPILER "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
configure_file(${CMAKE_CURRENT_LIST_DIR}/build_info.h.in ${PROJECT_BINARY_DIR}/generated/build_info.h @ONLY)
