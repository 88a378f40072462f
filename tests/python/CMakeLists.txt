# The `syncseg` Python module's tests (pytest, one ctest entry per file so that ctest -j
# spreads them), and the notebook-style example of data/python/, run as the README shows.
# Without the module (not found, or under the sanitizers: tools/python/) they are skipped.
set(syncseg_python_tests ps errors bounce simulation threads_and_signals install bench fig7_grid fig7_other_pieces)
if(NOT TARGET syncseg_python)
  foreach(unit IN LISTS syncseg_python_tests ITEMS example)
    add_test(NAME python_${unit}_test COMMAND ${CMAKE_COMMAND} -E echo "syncseg Python module not built: skipped")
    set_tests_properties(python_${unit}_test PROPERTIES LABELS python SKIP_REGULAR_EXPRESSION "not built: skipped")
  endforeach()
  return()
endif()

set(syncseg_python_environment
    "PYTHONPATH=${PROJECT_BINARY_DIR}/tools/python"
    "SYNCSEG_CLI=$<TARGET_FILE:syncseg>"
    "SYNCSEG_BUILD_DIR=${PROJECT_BINARY_DIR}"
    "SYNCSEG_PYTHON_INSTALL_DIR=${SYNCSEG_PYTHON_INSTALLED_AT}"
    "MPLBACKEND=Agg"
    "PYTHONDONTWRITEBYTECODE=1")  # no __pycache__ in the source tree
foreach(unit IN LISTS syncseg_python_tests)
  add_test(NAME python_${unit}_test
           COMMAND ${SYNCSEG_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_${unit}.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python_${unit}_test PROPERTIES LABELS python ENVIRONMENT "${syncseg_python_environment}")
endforeach()

add_test(NAME python_example_test
         COMMAND ${SYNCSEG_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/data/python/fig3_and_window_map.py
                 ${CMAKE_CURRENT_BINARY_DIR}/example_figures)
set_tests_properties(python_example_test PROPERTIES LABELS python ENVIRONMENT "${syncseg_python_environment}")
