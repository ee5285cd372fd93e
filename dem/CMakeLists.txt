# cairn_dem: the 2D discrete-element engine. No deal.II here (compile time, and the layering of
# ../shared/STYLE.md): Eigen for small vectors, MPI for the decomposition.
add_library(cairn_dem
  checkpoint.cc
  decomposition.cc
  error.cc
  neighbor_search.cc
  simulation.cc
  creep.cc
  lab/genesis.cc)
target_include_directories(cairn_dem PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cairn_dem PUBLIC Eigen3::Eigen MPI::MPI_CXX PRIVATE cairn_warnings)
