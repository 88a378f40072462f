# Installs the libraries into a scratch prefix and builds a small outside project
# against them with find_package(syncseg): the exported targets must be usable.
if(SYNCSEG_SANITIZE)
  return()  # the outside project is not built with the sanitizer runtime
endif()
add_test(NAME consumer_find_package
         COMMAND ${CMAKE_COMMAND}
                 -DSYNCSEG_BUILD_DIR=${PROJECT_BINARY_DIR}
                 -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/project
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
                 -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_consumer.cmake)
set_tests_properties(consumer_find_package PROPERTIES LABELS "install" TIMEOUT 300)
