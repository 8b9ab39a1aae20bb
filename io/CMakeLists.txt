# needlesteer_io: the layer between the engine and the GUI, one static library per domain (io/<domain>/,
# listed with their allowed dependencies in io/domains.cmake), and needlesteer_io, all of them together.
include(${CMAKE_CURRENT_SOURCE_DIR}/domains.cmake)
foreach(_domain ${NEEDLESTEER_IO_DOMAINS})
  needlesteer_library(needlesteer_io_${_domain} ${CMAKE_CURRENT_SOURCE_DIR}/${_domain})
  target_link_libraries(needlesteer_io_${_domain} PUBLIC needlesteer_engine)
  foreach(_used ${NEEDLESTEER_IO_USES_${_domain}})
    target_link_libraries(needlesteer_io_${_domain} PUBLIC needlesteer_io_${_used})
  endforeach()
endforeach()

# The third-party libraries each domain works with (PUBLIC where its headers include them).
target_link_libraries(needlesteer_io_common PRIVATE ${VTK_LIBRARIES} ${ITK_LIBRARIES} opencv_core CGAL::CGAL
  needlesteer::openigtlink SQLite::SQLite3)
target_include_directories(needlesteer_io_common SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
target_compile_definitions(needlesteer_io_common PRIVATE
  NEEDLESTEER_OPENIGTLINK_VERSION="${NEEDLESTEER_OPENIGTLINK_VERSION}")
target_include_directories(needlesteer_io_imaging SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
target_link_libraries(needlesteer_io_imaging PRIVATE ${ITK_LIBRARIES} nlohmann_json::nlohmann_json)
target_link_libraries(needlesteer_io_meshing PRIVATE ${VTK_LIBRARIES} CGAL::CGAL)
target_link_libraries(needlesteer_io_devices PUBLIC needlesteer::openigtlink)
target_link_libraries(needlesteer_io_camera PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio
  opencv_calib3d)
target_link_libraries(needlesteer_io_recording PRIVATE SQLite::SQLite3 nlohmann_json::nlohmann_json)
target_link_libraries(needlesteer_io_files PRIVATE ${VTK_LIBRARIES} nlohmann_json::nlohmann_json)
foreach(_domain common meshing files)
  vtk_module_autoinit(TARGETS needlesteer_io_${_domain} MODULES ${VTK_LIBRARIES})
endforeach()

add_library(needlesteer_io INTERFACE)
foreach(_domain ${NEEDLESTEER_IO_DOMAINS})
  target_link_libraries(needlesteer_io INTERFACE needlesteer_io_${_domain})
endforeach()
