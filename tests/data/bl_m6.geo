// ONERA M6 wing with a sharp trailing edge on a symmetry plane, in a
// hemispherical far field, for the sharp-geometry layer benchmark:
//   gmsh -3 bl_m6.geo -setstring cad /path/onera-m6-sharp-te.stp -o m6.msh -format msh41
// CAD faces: 1 far-field hemisphere, 2 symmetry plane y = 0, 3-12 the wing.
// Optional curvature refinement (benchmarks/README.md, the M6 smooth-part
// bound): -setnumber curv 24 -setnumber hmin 0.005 (elements per 2 pi of
// curvature, smallest size); curv 0, the default, leaves the uniform mesh.
SetFactory("OpenCASCADE");
If (!Exists(cad))
  cad = "../../../shared/cases/onera-m6-sharp-te.stp";
EndIf
DefineConstant[ h = {0.04, Name "wall size"}, H = {20, Name "far-field size"},
                curv = {0, Name "elements per 2 pi of curvature"}, hmin = {h, Name "smallest size"} ];
Merge StrCat(cad);
Mesh.MeshSizeExtendFromBoundary = 1;
Mesh.MeshSizeMin = hmin;
Mesh.MeshSizeFromCurvature = curv;
Mesh.MeshSizeMax = H;
MeshSize{ PointsOf{ Volume{:}; } } = H;
MeshSize{ PointsOf{ Surface{3:12}; } } = h;
Physical Surface("wall", 1) = {3:12};
Physical Surface("farfield", 2) = {1};
Physical Surface("symmetry", 3) = {2};
Physical Volume("fluid", 1) = {Volume{:}};
