# Executables: needlesteer (GUI) and needlesteer-cli (headless).
add_executable(needlesteer gui_main.cpp)
target_link_libraries(needlesteer PRIVATE needlesteer_ui needlesteer_warnings)
vtk_module_autoinit(TARGETS needlesteer MODULES ${VTK_LIBRARIES})

file(GLOB _cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(needlesteer-cli ${_cli_sources})
target_include_directories(needlesteer-cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(needlesteer-cli PRIVATE needlesteer_io needlesteer_plots nlohmann_json::nlohmann_json needlesteer_warnings)
