# Compiler settings shared by every NeedleSteer target.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Project code is warning-free; third-party headers come in as SYSTEM includes through imported targets.
add_library(needlesteer_warnings INTERFACE)
target_compile_options(needlesteer_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror)

if(NEEDLESTEER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # GCC 12's flow analysis under the sanitizers reports uninitialised boost::optional storage inside
  # CGAL's Labeled_mesh_domain_3 (inlined into our meshing code, so SYSTEM includes do not hide it); the
  # release build has no such warning.
  add_compile_options(-Wno-maybe-uninitialized)
endif()

# Helper: declare a NeedleSteer library from the sources under its folder.
# Sources are globbed (CONFIGURE_DEPENDS) so that adding a file is all it takes to add a translation unit.
function(needlesteer_library name dir)
  file(GLOB_RECURSE _srcs CONFIGURE_DEPENDS ${dir}/src/*.cpp)
  file(GLOB_RECURSE _hdrs CONFIGURE_DEPENDS ${dir}/include/*.hpp)
  add_library(${name} STATIC ${_srcs} ${_hdrs})
  target_include_directories(${name} PUBLIC ${dir}/include PRIVATE ${dir}/src)
  target_link_libraries(${name} PRIVATE needlesteer_warnings)
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()
