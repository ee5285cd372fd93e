# cairn_fem: the deal.II plane-strain elastic far field (explicit instantiation for
# dim = 2) and its rank-independent direct solver.
add_library(cairn_fem elastic_far_field.cc canonical_direct_solver.cc)
DEAL_II_SETUP_TARGET(cairn_fem)
# Consumers include "fem/elastic_far_field.h" and need deal.II's headers.
target_include_directories(cairn_fem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(cairn_fem SYSTEM PUBLIC ${DEAL_II_INCLUDE_DIRS})
# DEAL_II_SETUP_TARGET uses the plain target_link_libraries signature.
target_link_libraries(cairn_fem cairn_warnings)
