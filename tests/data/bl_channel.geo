// A flat channel 0.1 high between two walls (z = 0 and z = 0.1, tag 1), its
// four sides symmetry planes (tag 2): 20 layers of growth 1.2 from 1e-3
// (0.19 thick) from both walls would cross half way (benchmarks/gap_cases.sh).
//   gmsh -3 bl_channel.geo -o bl_channel.msh -format msh41
SetFactory("OpenCASCADE");
DefineConstant[ h = {0.05, Name "mesh size"} ];
Box(1) = {0, 0, 0, 1, 1, 0.1};
Mesh.MeshSizeMax = h;
Physical Surface("walls", 1) = {5, 6};
Physical Surface("sides", 2) = {1, 2, 3, 4};
Physical Volume("fluid", 1) = {1};
