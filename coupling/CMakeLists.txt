# cairn_coupling: the overlap layer between the far field (fem/) and the particles (dem/).
# Not written yet (issue 6); the target exists so that cases/ can link it when it lands.
add_library(cairn_coupling INTERFACE)
target_link_libraries(cairn_coupling INTERFACE cairn_dem)
if(TARGET cairn_fem)
  target_link_libraries(cairn_coupling INTERFACE cairn_fem)
endif()
