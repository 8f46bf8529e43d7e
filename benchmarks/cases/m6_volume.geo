// Layer benchmark case: tet mesh of the ONERA M6 domain (wing on the
// symmetry plane y = 0 inside a hemispherical far field of radius 100).
//   gmsh -3 m6_volume.geo -setstring cad /work/shared/cases/onera-m6-sharp-te.stp \
//        -setnumber hw 0.04 -setnumber hf 20 -o m6.msh -format msh41
// hw: mesh size at the CAD points of the wing (inside the box around it),
// hf: everywhere else (far field). No physical groups: the mesh's surface
// tags are the CAD face numbers; the benchmark tells the wing, the symmetry
// plane and the far field apart by geometry.
SetFactory("OpenCASCADE");
DefineConstant[ hw = 0.04, hf = 20, cad = "/work/shared/cases/onera-m6-sharp-te.stp" ];
Merge StrCat(cad);
MeshSize{ PointsOf{ Volume{:}; } } = hf;
MeshSize{ Point In BoundingBox{-0.5, -0.5, -0.5, 2.0, 2.0, 0.5} } = hw;
