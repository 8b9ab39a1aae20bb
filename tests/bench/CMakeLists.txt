# Google Benchmark programs: built, never run by ctest. Each *_bench.cpp is one program.
file(GLOB _engine_benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/engine_*_bench.cpp)
if(_engine_benches)
  add_executable(needlesteer_engine_bench ${_engine_benches})
  target_link_libraries(needlesteer_engine_bench PRIVATE needlesteer_engine benchmark::benchmark
    benchmark::benchmark_main needlesteer_warnings)
endif()
if(NOT NEEDLESTEER_ENGINE_ONLY)
  file(GLOB _io_benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io_*_bench.cpp)
  if(_io_benches)
    add_executable(needlesteer_io_bench ${_io_benches})
    target_link_libraries(needlesteer_io_bench PRIVATE needlesteer_io benchmark::benchmark
      benchmark::benchmark_main needlesteer_warnings)
  endif()
  # The GUI's live view: its own main (a QApplication); run it under xvfb-run.
  add_executable(needlesteer_ui_bench ${CMAKE_CURRENT_SOURCE_DIR}/ui_live_view_bench.cpp)
  target_link_libraries(needlesteer_ui_bench PRIVATE needlesteer_ui benchmark::benchmark needlesteer_warnings)
  vtk_module_autoinit(TARGETS needlesteer_ui_bench MODULES ${VTK_LIBRARIES})
endif()
