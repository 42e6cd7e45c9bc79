# An out-of-tree twintrace backend: a uniform grid over the spheres, walked by 3D-DDA. Built
# against an installed twintrace (find_package), loaded with --backend plugin:PATH.so.
cmake_minimum_required(VERSION 3.22)
project(twintrace_grid_backend LANGUAGES CXX)

find_package(twintrace 0.1 REQUIRED)

add_library(twintrace_backend_grid MODULE grid.cpp)
target_link_libraries(twintrace_backend_grid PRIVATE twintrace::backend)
target_compile_features(twintrace_backend_grid PRIVATE cxx_std_17)
set_target_properties(twintrace_backend_grid PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# -DGRID_PLANTED_BUG=1: the DDA skips a cell at every step (twintrace check-backend must catch it).
option(GRID_PLANTED_BUG "plant an off-by-one in the cell walk" OFF)
if(GRID_PLANTED_BUG)
  target_compile_definitions(twintrace_backend_grid PRIVATE GRID_PLANTED_BUG=1)
endif()
