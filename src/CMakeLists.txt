file(GLOB_RECURSE TT_LIB_SOURCES CONFIGURE_DEPENDS
  core/*.cpp scene/*.cpp backends/*.cpp render/*.cpp)
add_library(twintrace_lib STATIC ${TT_LIB_SOURCES})
target_include_directories(twintrace_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(twintrace_lib
  PUBLIC glm::glm TBB::tbb PkgConfig::OIIO
  PRIVATE tinyxml2::tinyxml2 embree twintrace_warnings)

file(GLOB TT_APP_SOURCES CONFIGURE_DEPENDS app/*.cpp)
add_executable(twintrace ${TT_APP_SOURCES})
target_link_libraries(twintrace PRIVATE twintrace_lib twintrace_warnings)

# Google Benchmark micro-benchmarks (issue 6): built when libbenchmark-dev is installed, never
# run by CTest. build/<dir>/src/twintrace_microbench
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(twintrace_microbench bench/micro_bench.cpp)
  target_link_libraries(twintrace_microbench PRIVATE twintrace_lib benchmark::benchmark twintrace_warnings)
  target_compile_definitions(twintrace_microbench PRIVATE TT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
