# Build facts for `twintrace --version` and the bench JSON's context block, written at configure
# time to <build>/generated/build_info.h: version (project()), git commit (short hash, "unknown"
# outside git), build type, compiler, ISA (native or portable, with the -march the compiler uses).
find_package(Git QUIET)
set(TT_GIT_COMMIT "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short HEAD
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE _tt_commit
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _tt_git_rc)
  if(_tt_git_rc EQUAL 0 AND _tt_commit)
    set(TT_GIT_COMMIT "${_tt_commit}")
  endif()
endif()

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
