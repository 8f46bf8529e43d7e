# One library target per folder; dependencies point down only:
#   base <- mesh <- io <- plex
#           mesh <- geometry <- operators <- adapt, layers
#   adapt, layers, plex <- coupling (operators over a distributed DMPlex)
add_subdirectory(base)
add_subdirectory(mesh)
add_subdirectory(io)
add_subdirectory(plex)
add_subdirectory(geometry)
add_subdirectory(operators)
add_subdirectory(adapt)
add_subdirectory(layers)
add_subdirectory(coupling)

# Umbrella target that consumers link: Lamina::lamina
add_library(lamina INTERFACE)
target_link_libraries(lamina INTERFACE lamina_base lamina_mesh lamina_io lamina_plex lamina_geometry lamina_operators lamina_adapt lamina_layers lamina_coupling)
add_library(Lamina::lamina ALIAS lamina)
