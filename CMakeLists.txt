cmake_minimum_required(VERSION 3.22)
project(twintrace LANGUAGES CXX VERSION 0.1)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(TWINTRACE_WERROR "Treat compiler warnings as errors" OFF)
option(TWINTRACE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TWINTRACE_NATIVE "Optimise for the build machine (-march=native)" ON)
option(TWINTRACE_TSAN "Build with ThreadSanitizer" OFF)
option(TWINTRACE_DISPATCH "One engine module per ISA path (SSE4.2/AVX2/AVX-512) chosen at start" OFF)

find_package(embree 3.0 REQUIRED)
find_package(glm REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(TBB REQUIRED)
find_package(GTest REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)  # only in the image module (src/core/oiio)
find_package(PNG REQUIRED)          # writes PNG frames without OpenImageIO (core/image.cpp)
find_package(OpenEXR 3 REQUIRED)    # writes EXR frames without OpenImageIO
# The viewer's window (src/view/window): GLFW, OpenGL 2 and Dear ImGui, whose GLFW and OpenGL2
# backends Debian ships as sources (compiled into the viewer, see src/CMakeLists.txt).
find_package(glfw3 3.3 REQUIRED)
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)

add_library(twintrace_warnings INTERFACE)
target_compile_options(twintrace_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(TWINTRACE_WERROR)
  target_compile_options(twintrace_warnings INTERFACE -Werror)
endif()
# No fused multiply-add contraction: the same expression must round the same way wherever the
# compiler inlines it, or "lossless" optimizations differ from the baseline by an ulp.
add_compile_options(-ffp-contract=off)
if(TWINTRACE_NATIVE)
  add_compile_options(-march=native)
endif()
if(TWINTRACE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(TWINTRACE_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_compile_definitions(TT_TSAN)  # render tiles on std::thread (see render/parallel.h)
  add_link_options(-fsanitize=thread)
endif()

include(GNUInstallDirs)
set(TT_DATA_SUBDIR "${CMAKE_INSTALL_DATADIR}/twintrace")
# Run-time modules (the OpenImageIO module; a dispatch build's engines): PREFIX/lib/twintrace,
# found from the binary by the relative path bin -> there (util/modules.cpp).
set(TT_MODULE_SUBDIR "${CMAKE_INSTALL_LIBDIR}/twintrace")
file(RELATIVE_PATH TT_MODULE_RELDIR "/p/${CMAKE_INSTALL_BINDIR}" "/p/${TT_MODULE_SUBDIR}")
include(cmake/build_info.cmake)

add_subdirectory(src)

# The installed tree: bin/twintrace and its data under share/twintrace in the source tree's
# layout (scenes/, reference/, tools/presets.txt, tools/thesis_tables.txt), so one lookup rule
# (util::findDataFile) serves both.
install(TARGETS twintrace RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS twintrace_oiio ${TT_ENGINE_MODULES} LIBRARY DESTINATION ${TT_MODULE_SUBDIR})
install(DIRECTORY scenes reference DESTINATION ${TT_DATA_SUBDIR})
install(FILES tools/presets.txt tools/thesis_tables.txt DESTINATION ${TT_DATA_SUBDIR}/tools)

# The plugin SDK (issue 21): include/twintrace/{plugin.h,backend.hpp} and a CMake package, so an
# out-of-tree backend (examples/grid_backend) does find_package(twintrace) and links the
# INTERFACE target twintrace::backend (the include folder). The package's version is the
# project's; the ABI a plugin is built for is TT_PLUGIN_ABI, checked by the host on load.
add_library(twintrace_backend_sdk INTERFACE)
target_include_directories(twintrace_backend_sdk INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src/backends/sdk> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(twintrace_backend_sdk PROPERTIES EXPORT_NAME backend)
install(TARGETS twintrace_backend_sdk EXPORT twintraceTargets)
install(FILES src/backends/sdk/twintrace/plugin.h src/backends/sdk/twintrace/backend.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/twintrace)
set(TT_CMAKE_SUBDIR "${CMAKE_INSTALL_LIBDIR}/cmake/twintrace")
install(EXPORT twintraceTargets NAMESPACE twintrace:: DESTINATION ${TT_CMAKE_SUBDIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/twintraceConfig.cmake.in ${PROJECT_BINARY_DIR}/twintraceConfig.cmake
                              INSTALL_DESTINATION ${TT_CMAKE_SUBDIR}
                              PATH_VARS CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_BINDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/twintraceConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/twintraceConfig.cmake ${PROJECT_BINARY_DIR}/twintraceConfigVersion.cmake
        DESTINATION ${TT_CMAKE_SUBDIR})

enable_testing()
add_subdirectory(tests)
