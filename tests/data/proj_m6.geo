// Volume mesh of a CAD domain for the projection tests (the ONERA M6 STEP by
// default: wing on a symmetry plane in a hemispherical far field). No
// physical groups: the mesh's surface tags are gmsh's entity tags, which are
// the CAD face numbers (mapping by --map gmsh); curves are saved too.
//   gmsh -3 proj_m6.geo -setstring cad /path/onera-m6-sharp-te.stp -setnumber h 0.1 -o m6.msh -format msh41
// then refine linearly without the geometry (new wall vertices off the CAD):
//   gmsh m6.msh -refine -o m6_fine.msh -format msh41
SetFactory("OpenCASCADE");
If (!Exists(h))
  h = 0.1;
EndIf
Merge StrCat(cad);
Mesh.MeshSizeMin = h;
Mesh.MeshSizeMax = 200 * h;
Mesh.MeshSizeFromCurvature = 12;
Mesh.MeshSizeExtendFromBoundary = 1;
