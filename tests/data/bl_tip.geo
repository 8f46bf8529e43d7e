// Swept thin blade with a sharp trailing edge ending at a flat tip, rooted on
// a symmetry plane: the ONERA M6 wing-tip configuration, small (issue 5).
// The tip's trailing-edge vertex joins the trailing edge (turn ~173 deg) and
// the two tip edges (90 deg): three sectors. The root sits on the symmetry
// plane y = 0, which the swept faces meet at 33.7 deg off square.
//   gmsh -3 bl_tip.geo -o bl_tip.msh -format msh41
// Physical surfaces: 1 blade (wall), 2 far field, 3 symmetry plane y = 0.
SetFactory("OpenCASCADE");
DefineConstant[ h = {0.08, Name "wall size"}, H = {0.5, Name "far-field size"} ];
Box(1) = {-1, 0, -1, 3.5, 1.5, 2};
// Section in the plane y = 0: blunt leading edge x = 0 (12 % thick), sharp
// trailing edge at x = 1; swept by 0.4 over the span 0.6.
Point(101) = {0, 0, -0.06, h};
Point(102) = {1, 0, 0, h};
Point(103) = {0, 0, 0.06, h};
Line(101) = {101, 102};
Line(102) = {102, 103};
Line(103) = {103, 101};
Curve Loop(101) = {101, 102, 103};
Plane Surface(101) = {101};
Extrude {0.4, 0.6, 0} { Surface{101}; }
BooleanDifference(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };
wall() = Surface In BoundingBox{-0.01, -0.01, -0.07, 1.41, 0.61, 0.07};
sym() = Surface In BoundingBox{-1.01, -0.01, -1.01, 2.51, 0.01, 1.01};
far() = Surface{:};
far() -= wall();
far() -= sym();
Mesh.MeshSizeMin = h;
Mesh.MeshSizeMax = H;
MeshSize{ PointsOf{ Surface{:}; } } = H;
MeshSize{ PointsOf{ Surface{wall()}; } } = h;
Physical Surface("wall", 1) = {wall()};
Physical Surface("farfield", 2) = {far()};
Physical Surface("symmetry", 3) = {sym()};
Physical Volume("fluid", 1) = {3};
