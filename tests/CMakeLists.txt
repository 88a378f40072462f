find_package(Catch2 2.13 REQUIRED)
include(Catch)

# The Catch2 v2 single header is slow to compile: it is precompiled once, in this
# otherwise empty library, and every test executable reuses that header.
add_library(syncseg_test_pch STATIC test_pch.cpp)
target_compile_features(syncseg_test_pch PUBLIC cxx_std_20)
target_link_libraries(syncseg_test_pch PUBLIC Catch2::Catch2WithMain syncseg_build_flags)
target_precompile_headers(syncseg_test_pch PRIVATE <catch2/catch.hpp>)

# syncseg_add_test(<name> SOURCES <files...> LIBS <targets...> [LABELS <labels...>] [SKIP_RETURN_CODE <n>])
# One executable per unit; ctest sees each TEST_CASE separately (catch_discover_tests).
# SKIP_RETURN_CODE: a test case that exits with it is shown as skipped (e.g. gnuplot missing).
function(syncseg_add_test name)
  cmake_parse_arguments(T "" "SKIP_RETURN_CODE" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE syncseg_test_pch ${T_LIBS} syncseg_build_flags)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_precompile_headers(${name} REUSE_FROM syncseg_test_pch)
  # Catch tag [long]: slow statistical cases, labelled "long" so the sanitizer run can
  # leave them out (ctest -LE long); everything else is discovered without them.
  if(NOT T_LABELS)
    get_filename_component(T_LABELS ${CMAKE_CURRENT_SOURCE_DIR} NAME)  # the unit's folder
  endif()
  set(skip)
  if(T_SKIP_RETURN_CODE)
    set(skip SKIP_RETURN_CODE ${T_SKIP_RETURN_CODE})
  endif()
  # A test case's name with a ';' reaches ctest cut at it, and the cut name then matches no
  # case: Catch runs nothing and exits 0. That must fail, not pass (it hid 11 cases until
  # 2026-12-18; test_case_names_check finds such names in the sources).
  set(unmatched FAIL_REGULAR_EXPRESSION "No test cases matched")
  # Tag [full]: runs of tens of minutes (the 1e9-event run), labelled "full"; CI leaves them
  # out (ctest -LE full), `ctest -L full` runs them.
  catch_discover_tests(${name} TEST_PREFIX "${name}:" TEST_SPEC "~[long]~[full]"
                       PROPERTIES LABELS "${T_LABELS}" ${skip} ${unmatched})
  # (One label only: a list would be split into separate properties on the way.)
  catch_discover_tests(${name} TEST_PREFIX "${name}:" TEST_SPEC "[long]"
                       PROPERTIES LABELS long ${skip} ${unmatched})
  catch_discover_tests(${name} TEST_PREFIX "${name}:" TEST_SPEC "[full]"
                       PROPERTIES LABELS full ${skip} ${unmatched})
endfunction()

# No TEST_CASE name with a ';' (see syncseg_add_test).
add_test(NAME test_case_names_check
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/test_case_names_check.cmake)
set_tests_properties(test_case_names_check PROPERTIES LABELS regression)

add_subdirectory(core)
add_subdirectory(tools)
add_subdirectory(consumer)
add_subdirectory(regression)
add_subdirectory(ps_analysis)
add_subdirectory(edmd)
add_subdirectory(python)
