// UGAWG hemisphere-cylinder body on a symmetry plane in its far field, for
// layer runs on a smooth body with a sliding outflow plane:
//   gmsh -3 bl_hc.geo -setstring cad /path/hemisph-cyl.stp -o hc.msh -format msh41
// Tags: 1 wall (hemisphere + cylinder), 2 far field, 3 symmetry plane,
// 4 outflow plane (the body ends on it: slide 3 and 4).
SetFactory("OpenCASCADE");
If (!Exists(cad))
  cad = "../../../shared/cases/hemisph-cyl.stp";
EndIf
DefineConstant[ h = {0.05, Name "wall size"}, H = {20, Name "far-field size"} ];
Merge StrCat(cad);
Mesh.MeshSizeExtendFromBoundary = 1;
Mesh.MeshSizeMin = h;
Mesh.MeshSizeMax = H;
MeshSize{ PointsOf{ Volume{:}; } } = H;
MeshSize{ PointsOf{ Surface{4, 5}; } } = h;
Physical Surface("wall", 1) = {4, 5};
Physical Surface("farfield", 2) = {1};
Physical Surface("symmetry", 3) = {2};
Physical Surface("outflow", 4) = {3};
Physical Volume("fluid", 1) = {Volume{:}};
