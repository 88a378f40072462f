find_package(Catch2 2.13 REQUIRED)
include(Catch)

# The Catch2 v2 single header is slow to compile: it is precompiled once, in this
# otherwise empty library, and every test executable reuses that header.
add_library(syncseg_test_pch STATIC test_pch.cpp)
target_compile_features(syncseg_test_pch PUBLIC cxx_std_20)
target_link_libraries(syncseg_test_pch PUBLIC Catch2::Catch2WithMain syncseg_build_flags)
target_precompile_headers(syncseg_test_pch PRIVATE <catch2/catch.hpp>)

# syncseg_add_test(<name> SOURCES <files...> LIBS <targets...> [LABELS <labels...>] [SKIP_RETURN_CODE <code>])
# One executable per unit; ctest sees each TEST_CASE separately (catch_discover_tests).
# SKIP_RETURN_CODE: a case that cannot set up what it tests exits with <code>, which ctest
# reports as skipped (Catch2 v2 has no skip of its own).
function(syncseg_add_test name)
  cmake_parse_arguments(T "" "SKIP_RETURN_CODE" "SOURCES;LIBS;LABELS" ${ARGN})
  set(skip "")
  if(DEFINED T_SKIP_RETURN_CODE)
    set(skip SKIP_RETURN_CODE ${T_SKIP_RETURN_CODE})
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE syncseg_test_pch ${T_LIBS} syncseg_build_flags)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_precompile_headers(${name} REUSE_FROM syncseg_test_pch)
  # Catch tag [long]: slow statistical cases, labelled "long" so the sanitizer run can
  # leave them out (ctest -LE long); everything else is discovered without them.
  if(NOT T_LABELS)
    get_filename_component(T_LABELS ${CMAKE_CURRENT_SOURCE_DIR} NAME)  # the unit's folder
  endif()
  catch_discover_tests(${name} TEST_PREFIX "${name}:" TEST_SPEC "~[long]"
                       PROPERTIES LABELS "${T_LABELS}" ${skip})
  # (One label only: a list would be split into separate properties on the way.)
  catch_discover_tests(${name} TEST_PREFIX "${name}:" TEST_SPEC "[long]"
                       PROPERTIES LABELS long ${skip})
endfunction()

add_subdirectory(core)
add_subdirectory(tools)
add_subdirectory(consumer)
add_subdirectory(regression)
add_subdirectory(ps_analysis)
add_subdirectory(edmd)
