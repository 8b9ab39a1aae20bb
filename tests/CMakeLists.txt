# Test suite: GoogleTest for engine and io, QtTest for ui. Labels: unit, gui, slow.
include(GoogleTest)

# One GoogleTest executable per layer and speed class; every *_test.cpp of a folder goes in it.
# SERIAL: the executable's tests run alone (RUN_SERIAL): the engine's slow tests keep a core busy for minutes,
# which starves the real-time GUI and guidance tests beside them on two cores (ui.guide_step_test failed so once,
# with three CPU burners also running).
function(needlesteer_gtest name label)
  cmake_parse_arguments(ARG "SERIAL" "" "GLOBS;LIBS" ${ARGN})
  file(GLOB _srcs CONFIGURE_DEPENDS ${ARG_GLOBS})
  if(NOT _srcs)
    return()
  endif()
  add_executable(${name} ${_srcs})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main needlesteer_warnings)
  target_compile_definitions(${name} PRIVATE NEEDLESTEER_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    NEEDLESTEER_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(_serial "")
  if(ARG_SERIAL)
    set(_serial RUN_SERIAL TRUE)
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS ${label} ENVIRONMENT "OPENBLAS_NUM_THREADS=1" ${_serial})
endfunction()

needlesteer_gtest(needlesteer_engine_tests unit GLOBS engine/*_test.cpp LIBS needlesteer_engine)
needlesteer_gtest(needlesteer_engine_slow_tests slow SERIAL GLOBS engine/*_slowtest.cpp LIBS needlesteer_engine)

if(NOT NEEDLESTEER_ENGINE_ONLY)
  needlesteer_gtest(needlesteer_io_tests unit GLOBS io/*_test.cpp LIBS needlesteer_io)
  needlesteer_gtest(needlesteer_io_slow_tests slow GLOBS io/*_slowtest.cpp LIBS needlesteer_io)
  # The robot-sim process test runs the real needlesteer-cli; the OpenIGTLink tests use the library as the
  # other end of the wire.
  add_dependencies(needlesteer_io_tests needlesteer-cli)
  target_link_libraries(needlesteer_io_tests PRIVATE needlesteer::openigtlink)
  # A few io tests check an internal piece directly (e.g. the simulated robot's plant).
  target_include_directories(needlesteer_io_tests PRIVATE ${PROJECT_SOURCE_DIR}/io/devices/src)
  # The figures rendered offscreen as the command line renders them: no QApplication, no display.
  needlesteer_gtest(needlesteer_plots_tests unit GLOBS plots/*_test.cpp LIBS needlesteer_plots)
  add_subdirectory(ui)
  add_subdirectory(app)
endif()

# Every #include against the layers of docs/architecture.md and the io domains of io/domains.cmake.
add_test(NAME layers.includes COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  -P ${PROJECT_SOURCE_DIR}/cmake/check_includes.cmake)
# The same check on a tree that breaks each rule once (tests/data/layers/): it must find all six.
add_test(NAME layers.includes.catches COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/data/layers
  -DDOMAINS=${PROJECT_SOURCE_DIR}/io/domains.cmake -DEXPECT_VIOLATIONS=6 -P ${PROJECT_SOURCE_DIR}/cmake/check_includes.cmake)
set_tests_properties(layers.includes layers.includes.catches PROPERTIES LABELS unit)

if(NEEDLESTEER_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
