// Cube body inside a box far field: 12 convex ridges, 8 convex corners.
SetFactory("OpenCASCADE");
DefineConstant[ h = {0.25, Name "wall size"}, H = {1.5, Name "far-field size"} ];
Box(1) = {-3, -3, -3, 6, 6, 6};
Box(2) = {-0.5, -0.5, -0.5, 1, 1, 1};
BooleanDifference(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };
wall() = Surface In BoundingBox{-0.6, -0.6, -0.6, 0.6, 0.6, 0.6};
far() = Surface{:};
far() -= wall();
MeshSize{ PointsOf{ Surface{wall()}; } } = h;
MeshSize{ PointsOf{ Surface{far()}; } } = H;
Physical Surface("wall", 1) = {wall()};
Physical Surface("farfield", 2) = {far()};
Physical Volume("fluid", 1) = {3};
