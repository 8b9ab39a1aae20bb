# Every third-party dependency, found from Debian 12 packages (scripts/packages.txt lists them).
# Nothing is downloaded at configure time.
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)

# SuiteSparse 5.12 ships no CMake package: find CHOLMOD and its companions by hand.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
foreach(_lib cholmod amd camd colamd ccolamd suitesparseconfig)
  find_library(SUITESPARSE_${_lib}_LIBRARY NAMES ${_lib} REQUIRED)
  list(APPEND _suitesparse_libs ${SUITESPARSE_${_lib}_LIBRARY})
endforeach()
find_package(BLAS REQUIRED)
find_package(LAPACK REQUIRED)
add_library(needlesteer::cholmod INTERFACE IMPORTED)
target_include_directories(needlesteer::cholmod SYSTEM INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(needlesteer::cholmod INTERFACE ${_suitesparse_libs} LAPACK::LAPACK BLAS::BLAS)

if(NEEDLESTEER_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(NEEDLESTEER_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

if(NOT NEEDLESTEER_ENGINE_ONLY)
  find_package(Qt5 5.15 REQUIRED COMPONENTS Core Gui Widgets Concurrent Charts OpenGL Test LinguistTools)
  find_package(VTK 9.1 REQUIRED COMPONENTS
    CommonCore CommonDataModel CommonColor CommonTransforms FiltersCore FiltersSources FiltersGeneral
    FiltersGeometry FiltersModeling ImagingCore ImagingGeneral IOImage IOXML IOGeometry IOLegacy
    InteractionStyle InteractionWidgets RenderingCore RenderingOpenGL2 RenderingVolume
    RenderingVolumeOpenGL2 RenderingAnnotation RenderingFreeType GUISupportQt)
  find_package(ITK 5.2 REQUIRED COMPONENTS ITKCommon ITKIOImageBase ITKIOGDCM ITKIONRRD ITKIOMeta
    ITKIONIFTI ITKImageIntensity ITKThresholding ITKConnectedComponents ITKLabelMap ITKBinaryMathematicalMorphology
    ITKImageFilterBase ITKSmoothing ITKImageGrid ITKGDCM)
  find_package(OpenCV 4.5 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)
  find_package(CGAL 5.5 REQUIRED COMPONENTS ImageIO)
  find_package(SQLite3 REQUIRED)

  # OpenIGTLink 1.11 exports variables, not a target: wrap them.
  find_package(OpenIGTLink REQUIRED)
  add_library(needlesteer::openigtlink INTERFACE IMPORTED)
  target_include_directories(needlesteer::openigtlink SYSTEM INTERFACE ${OpenIGTLink_INCLUDE_DIRS})
  find_library(OpenIGTLink_LIBRARY NAMES OpenIGTLink HINTS ${OpenIGTLink_LIBRARY_DIRS} REQUIRED)
  target_link_libraries(needlesteer::openigtlink INTERFACE ${OpenIGTLink_LIBRARY} Threads::Threads)
  set(NEEDLESTEER_OPENIGTLINK_VERSION
    "${OpenIGTLink_VERSION_MAJOR}.${OpenIGTLink_VERSION_MINOR}.${OpenIGTLink_VERSION_PATCH}")

  find_program(XVFB_RUN_EXECUTABLE xvfb-run)
endif()
