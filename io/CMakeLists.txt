# needlesteer_io: image import, phantom, segmentation, meshing, case files, recordings, device links.
needlesteer_library(needlesteer_io ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(needlesteer_io
  PUBLIC needlesteer_engine
  PRIVATE ${VTK_LIBRARIES} opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_calib3d CGAL::CGAL needlesteer::openigtlink SQLite::SQLite3
          nlohmann_json::nlohmann_json)
target_include_directories(needlesteer_io SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
target_link_libraries(needlesteer_io PRIVATE ${ITK_LIBRARIES})
target_compile_definitions(needlesteer_io PRIVATE
  NEEDLESTEER_OPENIGTLINK_VERSION="${NEEDLESTEER_OPENIGTLINK_VERSION}")
vtk_module_autoinit(TARGETS needlesteer_io MODULES ${VTK_LIBRARIES})
