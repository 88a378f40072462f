# core: the exact physics of one bead between two vibrated plates.
add_library(syncseg_core
  src/params.cpp
  src/contact.cpp
  src/bounce_engine.cpp
  src/riding.cpp
  src/ensemble.cpp)
add_library(syncseg::core ALIAS syncseg_core)
set_target_properties(syncseg_core PROPERTIES EXPORT_NAME core OUTPUT_NAME syncseg_core
                      POSITION_INDEPENDENT_CODE ON)
target_compile_features(syncseg_core PUBLIC cxx_std_20)
target_include_directories(syncseg_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(syncseg_core
  PUBLIC Eigen3::Eigen Boost::headers
  PRIVATE $<BUILD_INTERFACE:syncseg_build_flags>)

install(TARGETS syncseg_core EXPORT syncsegTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
