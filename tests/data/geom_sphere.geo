// Surface mesh of the unit sphere (radius 1, centre 0) for the discrete
// geometry tests: gmsh -2 geom_sphere.geo -setnumber h 0.05 -o out.msh -format msh41
SetFactory("OpenCASCADE");
If (!Exists(h))
  h = 0.1;
EndIf
Sphere(1) = {0, 0, 0, 1};
Mesh.MeshSizeMin = h;
Mesh.MeshSizeMax = h;
Physical Surface("sphere", 1) = {1};
