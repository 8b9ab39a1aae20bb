# needlesteer_plots: figures (plain data) and their rendering with QtCharts, the GUI's plotting library,
# offscreen into PNG files for the command line's reports. Uses the engine and Qt only.
needlesteer_library(needlesteer_plots ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(needlesteer_plots PUBLIC needlesteer_engine Qt5::Gui PRIVATE Qt5::Widgets Qt5::Charts)
