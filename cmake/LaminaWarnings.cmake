# lamina_target_defaults(target): warnings (and -Werror in CI) for our own code only.
function(lamina_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wshadow -Wno-unused-parameter)
  if(LAMINA_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

if(LAMINA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# lamina_folder_library(name DEPS dep ...): the library of one src/ folder,
# built from the folder's *.cpp files (an INTERFACE target while it has none).
function(lamina_folder_library name)
  cmake_parse_arguments(L "" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  if(sources)
    add_library(${name} ${sources})
    target_link_libraries(${name} PUBLIC ${L_DEPS})
    lamina_target_defaults(${name})
  else()
    add_library(${name} INTERFACE)
    target_link_libraries(${name} INTERFACE ${L_DEPS})
  endif()
endfunction()
