# cairn_dem: the 2D discrete-element engine. No deal.II here (compile time, and the layering of
# ../shared/STYLE.md): Eigen for small vectors, MPI for the decomposition.
set(CAIRN_DEM_SOURCES
  checkpoint.cc
  decomposition.cc
  error.cc
  neighbor_search.cc
  simulation.cc
  creep.cc
  lab/genesis.cc)
add_library(cairn_dem ${CAIRN_DEM_SOURCES})
target_include_directories(cairn_dem PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cairn_dem PUBLIC Eigen3::Eigen MPI::MPI_CXX PRIVATE cairn_warnings)

# cairn_dem_sanitized: the same engine built with AddressSanitizer and UndefinedBehaviorSanitizer
# (-O1 -g), linked in whole into build/cairn_sanitized and the sanitized unit tests in place of
# cairn_dem (the ctests labelled `sanitize`, tests/areas/sanitize.cmake). Only the engine is
# instrumented: deal.II-heavy code would make this build as long as the whole project's.
if(NOT CAIRN_SANITIZE)
  add_library(cairn_dem_sanitized STATIC ${CAIRN_DEM_SOURCES})
  target_include_directories(cairn_dem_sanitized PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(cairn_dem_sanitized PUBLIC Eigen3::Eigen MPI::MPI_CXX
                        PRIVATE cairn_warnings)
  target_compile_options(cairn_dem_sanitized PRIVATE -fsanitize=address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined -O1 -g)
  target_link_options(cairn_dem_sanitized INTERFACE -fsanitize=address,undefined)
endif()
