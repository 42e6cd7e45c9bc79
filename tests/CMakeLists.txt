# One GoogleTest file per module: tests/test_<module>.cpp, each its own executable.
file(GLOB TT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
include(GoogleTest)
foreach(src ${TT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE twintrace_lib GTest::gtest_main twintrace_warnings
                        tinyxml2::tinyxml2)  # tests read JUnit XML with a real parser
  target_compile_definitions(${name} PRIVATE
    TT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TT_BINARY="$<TARGET_FILE:twintrace>")
  add_dependencies(${name} twintrace)
  if(TWINTRACE_DISPATCH)  # test_app forces each ISA path
    target_compile_definitions(${name} PRIVATE TT_DISPATCH_ISAS="${TT_ISA_LIST}")
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_BINARY_DIR} DISCOVERY_TIMEOUT 60)
endforeach()

# Image regression (issue 3): every case of reference/manifest.txt on every backend it names,
# compared with its reference; any mismatch fails CTest, so CI. With CI=true a failing run
# writes its HTML report to out/regress-report (in the source folder).
add_test(NAME regress
  COMMAND twintrace regress --manifest reference/manifest.txt
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# install(): the installed binary finds its data under PREFIX/share/twintrace and regress runs
# from any folder (tools/test_install.sh installs to a temporary prefix).
add_test(NAME install COMMAND bash ${PROJECT_SOURCE_DIR}/tools/test_install.sh ${PROJECT_BINARY_DIR})

# The plugin SDK (issue 21): examples/grid_backend built against the installed tree as a separate
# project, checked with check-backend, render and regress; a planted bug and broken plugins fail.
add_test(NAME plugin COMMAND bash ${PROJECT_SOURCE_DIR}/tools/test_plugin.sh ${PROJECT_BINARY_DIR})
set_tests_properties(plugin PROPERTIES TIMEOUT 600)

# FLIP against NVIDIA's reference (flip-evaluator from PyPI, in a venv the script makes).
add_test(NAME flip_nvidia COMMAND bash ${PROJECT_SOURCE_DIR}/tools/test_flip.sh ${PROJECT_BINARY_DIR})
set_tests_properties(flip_nvidia PROPERTIES TIMEOUT 600)

# --version's commit (cmake/git_commit.cmake): HEAD at build time, rewritten only when HEAD
# moves, and from cmake/commit.txt in a `git archive` tarball.
add_test(NAME version_commit COMMAND bash ${PROJECT_SOURCE_DIR}/tools/test_version.sh)

# README's budget answer (issue 22) is made from reference/budget/budget.json by
# tools/budget_readme.sh; it fails when the section and the JSON disagree (rerun with --write).
add_test(NAME readme_budget
  COMMAND bash ${PROJECT_SOURCE_DIR}/tools/budget_readme.sh --check $<TARGET_FILE:twintrace>)
