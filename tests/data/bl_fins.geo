// A body with fins: a cylinder (axis x, radius 0.5, length 4) with four
// plate fins at the rear, in a box far field. The fin-body junctions are
// concave ridges (two along each fin root side, one at its front and back),
// the fin edges and the cylinder's end circles are convex.
SetFactory("OpenCASCADE");
DefineConstant[ h = {0.12, Name "wall size"}, H = {1.5, Name "far-field size"} ];
Cylinder(1) = {-2, 0, 0, 4, 0, 0, 0.5};
t = 0.1;  // fin thickness
Box(2) = {0.6, -t/2, 0.3, 0.9, t, 0.9};    // +z fin
Box(3) = {0.6, -t/2, -1.2, 0.9, t, 0.9};   // -z fin
Box(4) = {0.6, 0.3, -t/2, 0.9, 0.9, t};    // +y fin
Box(5) = {0.6, -1.2, -t/2, 0.9, 0.9, t};   // -y fin
BooleanUnion(6) = { Volume{1}; Delete; }{ Volume{2:5}; Delete; };
Box(7) = {-4, -3, -3, 8, 6, 6};
BooleanDifference(8) = { Volume{7}; Delete; }{ Volume{6}; Delete; };
wall() = Surface In BoundingBox{-2.1, -1.3, -1.3, 2.1, 1.3, 1.3};
far() = Surface{:};
far() -= wall();
MeshSize{ PointsOf{ Volume{8}; } } = H;
MeshSize{ PointsOf{ Surface{wall()}; } } = h;
Physical Surface("wall", 1) = {wall()};
Physical Surface("farfield", 2) = {far()};
Physical Volume("fluid", 1) = {8};
