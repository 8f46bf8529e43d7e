// Surface mesh of a CAD model for the geometry tests (ONERA M6 by default):
//   gmsh -2 geom_m6.geo -setstring cad /path/model.stp -setnumber h 0.05 -o out.msh -format msh41
// No physical groups: the mesh's surface tags are gmsh's entity tags.
SetFactory("OpenCASCADE");
If (!Exists(h))
  h = 0.05;
EndIf
Merge StrCat(cad);
Mesh.MeshSizeMin = h;
Mesh.MeshSizeMax = 400 * h;
Mesh.MeshSizeFromCurvature = 12;
Mesh.MeshSizeExtendFromBoundary = 1;
