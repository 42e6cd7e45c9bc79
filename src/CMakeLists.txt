# One static library per folder; each links only the layers beneath it, and tools/check_layers.py
# (run by every build) refuses an #include that reaches up or into a backend's internals:
#   util <- core <- scene <- backends/common <- backends/{thesis,embree,reference} <- backends <- render
#   <- metrics <- {bench, studies, regress, check} (siblings: none includes another) <- view (metrics and
#   below) <- app
# src/micro (Google Benchmark micro-benchmarks) is built apart, at the bottom of this file.
add_custom_target(tt_layer_check ALL
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_layers.py ${PROJECT_SOURCE_DIR}
  COMMENT "Checking that includes respect the layers")

# The OpenImageIO module and the folders modules are looked for in (util/modules.cpp).
set(TT_MODULE_DEFS TT_MODULE_RELDIR="${TT_MODULE_RELDIR}" TT_MODULE_BUILDDIR="${CMAKE_CURRENT_BINARY_DIR}")

# OpenImageIO in a module of its own (core/image_io.h), opened on first read or comparison: a
# process that only writes frames never loads it. Beside the twintrace executable in the build.
add_library(twintrace_oiio MODULE core/oiio/oiio_module.cpp)
target_include_directories(twintrace_oiio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(twintrace_oiio PRIVATE PkgConfig::OIIO twintrace_warnings)
set_target_properties(twintrace_oiio PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# The viewer's window: GLFW + OpenGL 2 + Dear ImGui. ImGui's two backends are third-party sources,
# compiled without the project's warnings (once: no ISA-dependent code).
set(TT_IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)
add_library(tt_imgui_backends STATIC ${TT_IMGUI_BACKENDS}/imgui_impl_glfw.cpp
                                     ${TT_IMGUI_BACKENDS}/imgui_impl_opengl2.cpp)
target_include_directories(tt_imgui_backends SYSTEM PUBLIC /usr/include/imgui/backends)
target_link_libraries(tt_imgui_backends PUBLIC PkgConfig::IMGUI glfw OpenGL::GL)
set_target_properties(tt_imgui_backends PROPERTIES POSITION_INDEPENDENT_CODE ON)

# One engine library: NAME+TT_SFX from the folder DIR, compiled with TT_OPTS and TT_DEFS.
function(tt_library name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  add_library(${name}${TT_SFX} STATIC ${srcs})
  target_include_directories(${name}${TT_SFX} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name}${TT_SFX} PRIVATE twintrace_warnings)
  target_compile_options(${name}${TT_SFX} PRIVATE ${TT_OPTS})
  target_compile_definitions(${name}${TT_SFX} PRIVATE ${TT_DEFS})
  if(TWINTRACE_DISPATCH)  # linked into shared engine modules: PIC, nothing exported
    set_target_properties(${name}${TT_SFX} PROPERTIES POSITION_INDEPENDENT_CODE ON
      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  endif()
  add_dependencies(${name}${TT_SFX} tt_layer_check)
endfunction()

# One built-in backend: the library tt_NAME from src/backends/NAME, on the seam, linking the extra
# libraries given; tt_backends (the table) links every one (TT_BUILTIN_BACKENDS).
macro(tt_backend name)
  tt_library(tt_${name} backends/${name})
  target_link_libraries(tt_${name}${TT_SFX} PUBLIC tt_backend_common${TT_SFX} PRIVATE ${ARGN})
  list(APPEND TT_BUILTIN_BACKENDS tt_${name}${TT_SFX})
endmacro()

# The engine: every layer, one static library per folder, names suffixed by TT_SFX, each compiled
# with the extra options TT_OPTS and definitions TT_DEFS (a dispatch build's ISA path).
macro(tt_engine)
  set(TT_BUILTIN_BACKENDS "")
  # String, file, data-file, progress and module helpers (standard library + dlfcn): the bottom
  # layer, beneath core.
  tt_library(tt_util util)
  target_link_libraries(tt_util${TT_SFX} PUBLIC ${CMAKE_DL_LIBS})
  # The data lookup (util::findDataFile): the install layout, and this build's source tree for
  # binaries that run from this build folder, wherever it is (issue 23).
  target_compile_definitions(tt_util${TT_SFX} PRIVATE ${TT_MODULE_DEFS} TT_DATA_SUBDIR="${TT_DATA_SUBDIR}"
                             TT_SOURCE_TREE="${PROJECT_SOURCE_DIR}" TT_BUILD_TREE="${PROJECT_BINARY_DIR}")

  tt_library(tt_core core)
  target_link_libraries(tt_core${TT_SFX} PUBLIC glm::glm tt_util${TT_SFX} PRIVATE PNG::PNG OpenEXR::OpenEXR)
  add_dependencies(tt_core${TT_SFX} twintrace_oiio)

  tt_library(tt_scene scene)
  target_link_libraries(tt_scene${TT_SFX} PUBLIC tt_core${TT_SFX} PRIVATE tinyxml2::tinyxml2)

  tt_library(tt_backend_common backends/common)
  target_link_libraries(tt_backend_common${TT_SFX} PUBLIC tt_scene${TT_SFX})

  # The built-in backends: a folder each, a line each of backends/table.cpp, and these targets.
  tt_backend(thesis TBB::tbb)
  tt_backend(embree embree)
  tt_backend(reference)

  # The backend table (table.cpp: one line per built-in) and the plugin loader (plugin.cpp).
  tt_library(tt_backends backends)
  target_include_directories(tt_backends${TT_SFX} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/backends/sdk)
  target_link_libraries(tt_backends${TT_SFX} PUBLIC tt_backend_common${TT_SFX} ${CMAKE_DL_LIBS}
                        PRIVATE ${TT_BUILTIN_BACKENDS})

  tt_library(tt_render render)
  # sqrt without errno (same results), so the SoA lanes (surface points, Phong, camera rays) vectorize.
  set_source_files_properties(render/surfaces.cpp render/shading.cpp render/renderer.cpp
                              PROPERTIES COMPILE_OPTIONS -fno-math-errno)
  target_link_libraries(tt_render${TT_SFX} PUBLIC tt_backends${TT_SFX} TBB::tbb)

  # Image differences, FLIP and the statistics of timed runs: what the viewer, bench and regress share.
  tt_library(tt_metrics metrics)
  target_link_libraries(tt_metrics${TT_SFX} PUBLIC tt_core${TT_SFX})

  # bench: the timing harness, presets timed, frame budgets, scaling, thesis tables, the baseline
  # gate and the JSON, report and plot writers.
  tt_library(tt_bench bench)
  target_link_libraries(tt_bench${TT_SFX} PUBLIC tt_metrics${TT_SFX} tt_render${TT_SFX}
                        nlohmann_json::nlohmann_json)
  # build_info.h (cmake/build_info.cmake): version, commit, build type and flags for the JSON context.
  target_include_directories(tt_bench${TT_SFX} PUBLIC ${PROJECT_BINARY_DIR}/generated)

  # The numerical stress study (twintrace stress).
  tt_library(tt_studies studies)
  target_link_libraries(tt_studies${TT_SFX} PUBLIC tt_metrics${TT_SFX} tt_render${TT_SFX}
                        nlohmann_json::nlohmann_json)

  # The image regression: manifest, cases, reports (twintrace regress).
  tt_library(tt_regress regress)
  target_link_libraries(tt_regress${TT_SFX} PUBLIC tt_metrics${TT_SFX} tt_render${TT_SFX}
                        nlohmann_json::nlohmann_json)

  # The viewer without its window (frame loop, camera, compare views, benchmark): tested headless.
  # The backend conformance suite (twintrace check-backend, tests/test_check.cpp).
  tt_library(tt_check check)
  target_link_libraries(tt_check${TT_SFX} PUBLIC tt_render${TT_SFX})

  tt_library(tt_view view)
  target_link_libraries(tt_view${TT_SFX} PUBLIC tt_metrics${TT_SFX} tt_render${TT_SFX})

  tt_library(tt_view_window view/window)
  target_link_libraries(tt_view_window${TT_SFX} PUBLIC tt_view${TT_SFX} PRIVATE tt_imgui_backends)

  # Everything a verb or a test links: the top library.
  add_library(twintrace_lib${TT_SFX} INTERFACE)
  target_link_libraries(twintrace_lib${TT_SFX} INTERFACE tt_bench${TT_SFX} tt_studies${TT_SFX}
                        tt_regress${TT_SFX} tt_check${TT_SFX} tt_view${TT_SFX})
endmacro()

file(GLOB TT_APP_SOURCES CONFIGURE_DEPENDS app/*.cpp)
list(REMOVE_ITEM TT_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/app/launcher.cpp)

if(NOT TWINTRACE_DISPATCH)
  set(TT_SFX "")
  set(TT_OPTS "")
  set(TT_DEFS "")
  tt_engine()
  add_executable(twintrace ${TT_APP_SOURCES})
  target_link_libraries(twintrace PRIVATE twintrace_lib tt_view_window CLI11::CLI11 twintrace_warnings)
else()
  # Runtime ISA dispatch (issue 13): the whole engine once per ISA path (name=-march), each a
  # self-contained shared module libtwintrace_engine_NAME.so exporting only twintrace_engine_main
  # (hidden visibility, -Bsymbolic, static libraries' symbols excluded: no inline function
  # compiled for one -march can stand in for another's), and the twintrace executable a small
  # launcher (app/launcher.cpp) that picks the best path the CPU runs (cpuid; TWINTRACE_ISA
  # forces one) and opens it. The tests link the lowest path's libraries (no suffix).
  set(TT_ISA_PATHS "sse2=x86-64" "sse4.2=x86-64-v2" "avx2=x86-64-v3" "avx512=x86-64-v4")
  set(TT_ISA_NAMES "")
  set(TT_ENGINE_MODULES "")
  foreach(path ${TT_ISA_PATHS})
    string(REPLACE "=" ";" pair ${path})
    list(GET pair 0 isa)
    list(GET pair 1 march)
    if(TT_ISA_NAMES)
      string(MAKE_C_IDENTIFIER "_${isa}" TT_SFX)
    else()
      set(TT_SFX "")  # the lowest path: the libraries the tests link
    endif()
    list(APPEND TT_ISA_NAMES ${isa})
    set(TT_OPTS -march=${march})
    set(TT_DEFS TT_ISA_PATH="${isa}" TT_ISA_MARCH="${march}")
    tt_engine()
    add_library(twintrace_engine_${isa} MODULE ${TT_APP_SOURCES})
    target_compile_options(twintrace_engine_${isa} PRIVATE ${TT_OPTS})
    target_compile_definitions(twintrace_engine_${isa} PRIVATE TT_ENGINE_MODULE ${TT_DEFS})
    target_link_libraries(twintrace_engine_${isa} PRIVATE twintrace_lib${TT_SFX} tt_view_window${TT_SFX}
                          CLI11::CLI11 twintrace_warnings -Wl,-Bsymbolic -Wl,--exclude-libs,ALL)
    set_target_properties(twintrace_engine_${isa} PROPERTIES CXX_VISIBILITY_PRESET hidden
                          VISIBILITY_INLINES_HIDDEN ON PREFIX "lib")
    list(APPEND TT_ENGINE_MODULES twintrace_engine_${isa})
  endforeach()
  string(REPLACE ";" "," TT_ISA_LIST "${TT_ISA_NAMES}")
  add_executable(twintrace app/launcher.cpp util/modules.cpp)
  target_include_directories(twintrace PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(twintrace PRIVATE ${TT_MODULE_DEFS} TT_ISA_LIST="${TT_ISA_LIST}")
  target_link_libraries(twintrace PRIVATE ${CMAKE_DL_LIBS} twintrace_warnings)
  add_dependencies(twintrace ${TT_ENGINE_MODULES} twintrace_oiio)
  set(TT_ENGINE_MODULES ${TT_ENGINE_MODULES} PARENT_SCOPE)
  set(TT_ISA_LIST ${TT_ISA_LIST} PARENT_SCOPE)
endif()

# Google Benchmark micro-benchmarks (issue 6): built when libbenchmark-dev is installed, never
# run by CTest. build/<dir>/src/twintrace_microbench
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(twintrace_microbench micro/micro_bench.cpp)
  target_link_libraries(twintrace_microbench PRIVATE twintrace_lib benchmark::benchmark twintrace_warnings)
  target_compile_definitions(twintrace_microbench PRIVATE TT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
