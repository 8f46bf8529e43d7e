// Sphere-in-box volume mesh for the reprojection tests: the box [-1,1]^3
// minus the ball of radius R = 0.5 at the origin. Physical surfaces: box
// faces 1..6 (xmin xmax ymin ymax zmin zmax), sphere 7; volume 1.
//   gmsh -3 proj_sphere_box.geo -setnumber h 0.25 -o coarse.msh -format msh41
// then refine linearly without the geometry (new vertices on the flat facets):
//   gmsh coarse.msh -refine -o fine.msh -format msh41
SetFactory("OpenCASCADE");
If (!Exists(h))
  h = 0.25;
EndIf
R = 0.5;
Box(1) = {-1, -1, -1, 2, 2, 2};
Sphere(2) = {0, 0, 0, R};
BooleanDifference(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };
Mesh.MeshSizeMin = h;
Mesh.MeshSizeMax = h;
eps = 1e-6;
Physical Surface("xmin", 1) = Surface In BoundingBox{-1-eps, -1-eps, -1-eps, -1+eps, 1+eps, 1+eps};
Physical Surface("xmax", 2) = Surface In BoundingBox{1-eps, -1-eps, -1-eps, 1+eps, 1+eps, 1+eps};
Physical Surface("ymin", 3) = Surface In BoundingBox{-1-eps, -1-eps, -1-eps, 1+eps, -1+eps, 1+eps};
Physical Surface("ymax", 4) = Surface In BoundingBox{-1-eps, 1-eps, -1-eps, 1+eps, 1+eps, 1+eps};
Physical Surface("zmin", 5) = Surface In BoundingBox{-1-eps, -1-eps, -1-eps, 1+eps, 1+eps, -1+eps};
Physical Surface("zmax", 6) = Surface In BoundingBox{-1-eps, -1-eps, 1-eps, 1+eps, 1+eps, 1+eps};
Physical Surface("sphere", 7) = Surface In BoundingBox{-R-eps, -R-eps, -R-eps, R+eps, R+eps, R+eps};
Physical Volume("fluid", 1) = {3};
