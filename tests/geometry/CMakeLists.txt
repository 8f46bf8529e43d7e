# One test executable per geometry module.
foreach(module analytic bvh geometry discrete occ mapping ridge)
  lamina_add_test(NAME geometry_${module}_test SOURCES ${module}_test.cpp LIBS lamina_geometry lamina_io)
endforeach()
