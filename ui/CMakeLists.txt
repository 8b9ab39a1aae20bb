# needlesteer_ui: windows, views, panels, workflow steps, undo, translations.
set(CMAKE_AUTOMOC ON)
set(CMAKE_AUTORCC ON)
needlesteer_library(needlesteer_ui ${CMAKE_CURRENT_SOURCE_DIR})
target_sources(needlesteer_ui PRIVATE ${PROJECT_SOURCE_DIR}/resources/needlesteer.qrc)
target_link_libraries(needlesteer_ui
  PUBLIC needlesteer_io Qt5::Widgets ${VTK_LIBRARIES}
  PRIVATE Qt5::Concurrent Qt5::Charts)
vtk_module_autoinit(TARGETS needlesteer_ui MODULES ${VTK_LIBRARIES})
