# Reader fuzzing.
#  - fuzz_readers_mutation: deterministic mutation test of every reader (CTest).
#  - With LAMINA_FUZZ=ON and clang: libFuzzer targets fuzz_msh, fuzz_medit,
#    fuzz_sol and the corpus writer fuzz_seeds (see scripts/fuzz.sh).
add_library(lamina_fuzz_harness STATIC harness.cpp seeds.cpp mutate.cpp)
target_link_libraries(lamina_fuzz_harness PUBLIC lamina_io)
target_include_directories(lamina_fuzz_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
lamina_target_defaults(lamina_fuzz_harness)

lamina_add_test(NAME fuzz_readers_mutation SOURCES mutation_test.cpp LIBS lamina_fuzz_harness)

if(LAMINA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LAMINA_FUZZ=ON needs clang++ (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(LAMINA_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  foreach(name fuzz_msh fuzz_medit fuzz_sol)
    add_executable(${name} ${name}.cpp)
    target_link_libraries(${name} PRIVATE lamina_fuzz_harness)
    target_compile_options(${name} PRIVATE ${LAMINA_FUZZ_FLAGS})
    target_link_options(${name} PRIVATE ${LAMINA_FUZZ_FLAGS})
    lamina_target_defaults(${name})
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  endforeach()
  add_executable(fuzz_seeds fuzz_seeds.cpp)
  target_link_libraries(fuzz_seeds PRIVATE lamina_fuzz_harness)
  lamina_target_defaults(fuzz_seeds)
  set_target_properties(fuzz_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endif()
