# needlesteer_engine: FE models, constraints, solvers, inverse controller.
# C++ std + Eigen + SuiteSparse only: no Qt, VTK, ITK or OpenCV header may appear under engine/.
needlesteer_library(needlesteer_engine ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(needlesteer_engine PUBLIC Eigen3::Eigen needlesteer::cholmod Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(needlesteer_engine PUBLIC NEEDLESTEER_VERSION="${PROJECT_VERSION}")
