# Fails on a Catch TEST_CASE name with a ';', '[' or ']' in any test source: ctest gets the
# names cut at a ';' (and joined across one after an unbalanced '[', CMake's list rule), the
# cut name matches no case, and the case silently never runs (syncseg_add_test
# also fails such a test at run time: FAIL_REGULAR_EXPRESSION "No test cases matched").
# Run as: cmake -DROOT=<source dir> -P test_case_names_check.cmake
file(GLOB_RECURSE sources "${ROOT}/tests/*.cpp")
set(bad "")
foreach(source ${sources})
  file(READ "${source}" text)
  # The name is the first string literal after TEST_CASE( (possibly on the next line). The
  # text is matched as one string: a list (MATCHALL) would be split at the ';' looked for.
  if(text MATCHES "TEST_CASE\\([ \t\r\n]*\"[^\"]*(;|\\[|\\])")
    list(APPEND bad "${source}")
  endif()
endforeach()
if(bad)
  list(REMOVE_DUPLICATES bad)
  string(REPLACE ";" "\n  " shown "${bad}")
  message(FATAL_ERROR "TEST_CASE names with a ';', '[' or ']' (ctest would run nothing for them):\n  ${shown}")
endif()
