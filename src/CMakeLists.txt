# One static library per folder; each links only the layers beneath it, and tools/check_layers.py
# (run by every build) refuses an #include that reaches up or into a backend's internals:
#   util <- core <- scene <- backends/common <- backends/{thesis,embree,reference} <- backends <- render
#   <- compare <- view <- app
add_custom_target(tt_layer_check ALL
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_layers.py ${PROJECT_SOURCE_DIR}
  COMMENT "Checking that includes respect the layers")

function(tt_library name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE twintrace_warnings)
  add_dependencies(${name} tt_layer_check)
endfunction()

# String and file helpers (standard library only): the bottom layer, beneath core.
tt_library(tt_util util)
target_link_libraries(tt_util PUBLIC ${CMAKE_DL_LIBS})
target_compile_definitions(tt_util PRIVATE TT_MODULE_RELDIR="${TT_MODULE_RELDIR}"
                                           TT_MODULE_BUILDDIR="${CMAKE_CURRENT_BINARY_DIR}")

# OpenImageIO in a module of its own (core/image_io.h), opened on first read or comparison: a
# process that only writes frames never loads it. Beside the twintrace executable in the build.
add_library(twintrace_oiio MODULE core/oiio/oiio_module.cpp)
target_include_directories(twintrace_oiio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(twintrace_oiio PRIVATE PkgConfig::OIIO twintrace_warnings)
set_target_properties(twintrace_oiio PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

tt_library(tt_core core)
target_link_libraries(tt_core PUBLIC glm::glm PRIVATE PNG::PNG OpenEXR::OpenEXR)
add_dependencies(tt_core twintrace_oiio)
target_link_libraries(tt_core PUBLIC tt_util)

tt_library(tt_scene scene)
target_link_libraries(tt_scene PUBLIC tt_core PRIVATE tinyxml2::tinyxml2)

tt_library(tt_backend_common backends/common)
target_link_libraries(tt_backend_common PUBLIC tt_scene)

tt_library(tt_thesis backends/thesis)
target_link_libraries(tt_thesis PUBLIC tt_backend_common PRIVATE TBB::tbb)

tt_library(tt_embree backends/embree)
target_link_libraries(tt_embree PUBLIC tt_backend_common PRIVATE embree)

tt_library(tt_reference backends/reference)
target_link_libraries(tt_reference PUBLIC tt_backend_common)

tt_library(tt_backends backends)
target_link_libraries(tt_backends PUBLIC tt_backend_common PRIVATE tt_thesis tt_embree tt_reference)

tt_library(tt_render render)
target_link_libraries(tt_render PUBLIC tt_backends TBB::tbb)

tt_library(tt_compare compare)
target_link_libraries(tt_compare PUBLIC tt_render nlohmann_json::nlohmann_json PRIVATE tt_scene)
# build_info.h (cmake/build_info.cmake): version, commit, build type and flags for the JSON context.
target_include_directories(tt_compare PUBLIC ${PROJECT_BINARY_DIR}/generated)

# The viewer without its window (frame loop, camera, compare views, benchmark): tested headless.
tt_library(tt_view view)
target_link_libraries(tt_view PUBLIC tt_compare)

# The viewer's window: GLFW + OpenGL 2 + Dear ImGui. ImGui's two backends are third-party sources,
# compiled without the project's warnings.
set(TT_IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)
add_library(tt_imgui_backends STATIC ${TT_IMGUI_BACKENDS}/imgui_impl_glfw.cpp
                                     ${TT_IMGUI_BACKENDS}/imgui_impl_opengl2.cpp)
target_include_directories(tt_imgui_backends SYSTEM PUBLIC /usr/include/imgui/backends)
target_link_libraries(tt_imgui_backends PUBLIC PkgConfig::IMGUI glfw OpenGL::GL)
tt_library(tt_view_window view/window)
target_link_libraries(tt_view_window PUBLIC tt_view PRIVATE tt_imgui_backends)

# Everything a verb or a test links: the top library.
add_library(twintrace_lib INTERFACE)
target_link_libraries(twintrace_lib INTERFACE tt_compare tt_view)

file(GLOB TT_APP_SOURCES CONFIGURE_DEPENDS app/*.cpp)
add_executable(twintrace ${TT_APP_SOURCES})
target_link_libraries(twintrace PRIVATE twintrace_lib tt_view_window CLI11::CLI11 twintrace_warnings)


# Google Benchmark micro-benchmarks (issue 6): built when libbenchmark-dev is installed, never
# run by CTest. build/<dir>/src/twintrace_microbench
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(twintrace_microbench bench/micro_bench.cpp)
  target_link_libraries(twintrace_microbench PRIVATE twintrace_lib benchmark::benchmark twintrace_warnings)
  target_compile_definitions(twintrace_microbench PRIVATE TT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
