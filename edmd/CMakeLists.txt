# edmd: the event-driven simulator of the bilayer (and of hard spheres in a periodic cube).
add_library(syncseg_edmd
  src/cells.cpp
  src/params.cpp
  src/scheduler.cpp
  src/simulation.cpp
  src/predictions.cpp
  src/events.cpp
  src/invariants.cpp
  src/checkpoint.cpp
  src/observers/segregation.cpp
  src/observers/collision_angles.cpp
  src/observers/plate_phases.cpp
  src/observers/snapshots.cpp
  src/observers/time_scales.cpp)
add_library(syncseg::edmd ALIAS syncseg_edmd)
set_target_properties(syncseg_edmd PROPERTIES EXPORT_NAME edmd OUTPUT_NAME syncseg_edmd
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(syncseg_edmd PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(syncseg_edmd
  PUBLIC syncseg::core Eigen3::Eigen
  PRIVATE $<BUILD_INTERFACE:syncseg_build_flags>)

install(TARGETS syncseg_edmd EXPORT syncsegTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
