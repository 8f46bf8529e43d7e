// The annulus between two coaxial cylinders (radii 0.5 and 0.6, height 1):
// both cylinders are walls (tag 1) facing each other across a 0.1 gap, the
// two end rings symmetry planes (tag 2) (benchmarks/gap_cases.sh).
//   gmsh -3 bl_annulus.geo -o bl_annulus.msh -format msh41
SetFactory("OpenCASCADE");
DefineConstant[ h = {0.05, Name "mesh size"} ];
Cylinder(1) = {0, 0, 0, 0, 0, 1, 0.6};
Cylinder(2) = {0, 0, 0, 0, 0, 1, 0.5};
BooleanDifference(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };
Mesh.MeshSizeMax = h;
ends() = Surface In BoundingBox{-0.61, -0.61, -0.01, 0.61, 0.61, 0.01};
ends() += Surface In BoundingBox{-0.61, -0.61, 0.99, 0.61, 0.61, 1.01};
cyl() = Surface{:};
cyl() -= ends();
Physical Surface("walls", 1) = {cyl()};
Physical Surface("ends", 2) = {ends()};
Physical Volume("fluid", 1) = {3};
