# QtTest GUI tests: one executable per *_test.cpp, run under xvfb-run when there is no display.
set(CMAKE_AUTOMOC ON)
file(GLOB _ui_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(_src ${_ui_tests})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_link_libraries(${_name} PRIVATE needlesteer_ui Qt5::Test Qt5::Charts needlesteer_warnings)
  vtk_module_autoinit(TARGETS ${_name} MODULES ${VTK_LIBRARIES})
  target_compile_definitions(${_name} PRIVATE NEEDLESTEER_TEST_OUTPUT_DIR="${PROJECT_BINARY_DIR}/test-output"
    NEEDLESTEER_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  if(XVFB_RUN_EXECUTABLE)
    add_test(NAME ui.${_name} COMMAND ${XVFB_RUN_EXECUTABLE} -a -s "-screen 0 1600x1200x24" $<TARGET_FILE:${_name}>)
  else()
    add_test(NAME ui.${_name} COMMAND ${_name})
  endif()
  set_tests_properties(ui.${_name} PROPERTIES LABELS gui TIMEOUT 300
    ENVIRONMENT "QT_QPA_PLATFORM=xcb;LIBGL_ALWAYS_SOFTWARE=1")
endforeach()
