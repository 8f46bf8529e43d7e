// Cylinder body (radius 0.5, axis x from 0 to 4, flat ends) on the
// symmetry plane y = 0 of a box far field, its volume mesh growing fast
// off the wall (size h at the wall, H away): thick layers (20 of growth
// 1.2 from h / 100) reach the first volume vertices off the wall, as on the
// UGAWG hemisphere-cylinder with a coarse volume mesh.
//   gmsh -3 bl_cyl.geo -o bl_cyl.msh -format msh41
// Physical surfaces: 1 the cylinder (wall), 2 far field, 3 symmetry y = 0.
SetFactory("OpenCASCADE");
DefineConstant[ h = {0.1, Name "wall size"}, H = {1.5, Name "far-field size"} ];
Box(1) = {-3, 0, -3, 10, 3, 6};
Cylinder(2) = {0, 0, 0, 4, 0, 0, 0.5};
BooleanDifference(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };
wall() = Surface In BoundingBox{-0.01, -0.01, -0.51, 4.01, 0.51, 0.51};
sym() = Surface In BoundingBox{-3.01, -0.01, -3.01, 7.01, 0.01, 3.01};
far() = Surface{:};
far() -= wall();
far() -= sym();
Mesh.MeshSizeExtendFromBoundary = 1;
Mesh.MeshSizeMin = h;
Mesh.MeshSizeMax = H;
MeshSize{ PointsOf{ Volume{:}; } } = H;
MeshSize{ PointsOf{ Surface{wall()}; } } = h;
Physical Surface("wall", 1) = {wall()};
Physical Surface("farfield", 2) = {far()};
Physical Surface("symmetry", 3) = {sym()};
Physical Volume("fluid", 1) = {3};
