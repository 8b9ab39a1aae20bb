# needlesteer_ui: windows, views, panels, workflow steps, undo, translations; needlesteer_plots (ui/plots/):
# the figures that the command line renders too.
add_subdirectory(plots)
set(CMAKE_AUTOMOC ON)
set(CMAKE_AUTORCC ON)

# Translations: translations/*.ts compiled to .qm and embedded as :/i18n/*.qm.
file(GLOB _ts_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/translations/*.ts)
set_source_files_properties(${_ts_files} PROPERTIES OUTPUT_LOCATION ${CMAKE_CURRENT_BINARY_DIR}/i18n)
qt5_add_translation(_qm_files ${_ts_files})
set(_i18n_qrc ${CMAKE_CURRENT_BINARY_DIR}/i18n.qrc)
set(_qrc_body "<!DOCTYPE RCC>\n<RCC version=\"1.0\">\n  <qresource prefix=\"/i18n\">\n")
foreach(_qm ${_qm_files})
  get_filename_component(_qm_name ${_qm} NAME)
  string(APPEND _qrc_body "    <file alias=\"${_qm_name}\">${_qm}</file>\n")
endforeach()
string(APPEND _qrc_body "  </qresource>\n</RCC>\n")
file(WRITE ${_i18n_qrc}.in "${_qrc_body}")
configure_file(${_i18n_qrc}.in ${_i18n_qrc} COPYONLY)
# Not AUTORCC: the .qm files are build outputs, and this rule waits for them.
qt5_add_resources(_i18n_sources ${_i18n_qrc} OPTIONS -name i18n)

needlesteer_library(needlesteer_ui ${CMAKE_CURRENT_SOURCE_DIR})
target_sources(needlesteer_ui PRIVATE ${PROJECT_SOURCE_DIR}/resources/needlesteer.qrc ${_i18n_sources})
target_link_libraries(needlesteer_ui
  PUBLIC needlesteer_io needlesteer_plots Qt5::Widgets ${VTK_LIBRARIES}
  PRIVATE Qt5::Concurrent Qt5::Charts)
vtk_module_autoinit(TARGETS needlesteer_ui MODULES ${VTK_LIBRARIES})
