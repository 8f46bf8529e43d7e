# One library target per folder; dependencies point down only:
#   base <- mesh <- io <- plex
add_subdirectory(base)
add_subdirectory(mesh)
add_subdirectory(io)
add_subdirectory(plex)

# Umbrella target that consumers link: Lamina::lamina
add_library(lamina INTERFACE)
target_link_libraries(lamina INTERFACE lamina_base lamina_mesh lamina_io lamina_plex)
add_library(Lamina::lamina ALIAS lamina)
