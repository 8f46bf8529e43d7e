// An L-shaped step on a floor; the fluid is the box above and around it.
// Walls: the floor z = 0 and the step; the four sides are symmetry planes
// (tag 3), the top is the far field (tag 2). The step's foot (6 lines) and its
// re-entrant vertical edge are concave ridges, meeting at a concave corner
// (pattern 0x3); its top outline and 5 other vertical edges are convex.
SetFactory("OpenCASCADE");
DefineConstant[ h = {0.2, Name "wall size"}, H = {0.6, Name "far-field size"} ];
Box(1) = {0, 0, 0, 4, 4, 2};
Box(2) = {1, 1, 0, 2, 2, 0.5};
Box(3) = {2, 2, 0, 1, 1, 0.5};
BooleanDifference(4) = { Volume{2}; Delete; }{ Volume{3}; Delete; };  // the L
BooleanDifference(5) = { Volume{1}; Delete; }{ Volume{4}; Delete; };
floor() = Surface In BoundingBox{-0.1, -0.1, -0.1, 4.1, 4.1, 0.1};
step() = Surface In BoundingBox{0.9, 0.9, -0.1, 3.1, 3.1, 0.6};
wall() = floor();
wall() += step();
sides() = Surface In BoundingBox{-0.1, -0.1, -0.1, 0.1, 4.1, 2.1};
sides() += Surface In BoundingBox{3.9, -0.1, -0.1, 4.1, 4.1, 2.1};
sides() += Surface In BoundingBox{-0.1, -0.1, -0.1, 4.1, 0.1, 2.1};
sides() += Surface In BoundingBox{-0.1, 3.9, -0.1, 4.1, 4.1, 2.1};
far() = Surface In BoundingBox{-0.1, -0.1, 1.9, 4.1, 4.1, 2.1};
MeshSize{ PointsOf{ Volume{5}; } } = H;
MeshSize{ PointsOf{ Surface{step()}; } } = h;
Physical Surface("wall", 1) = {wall()};
Physical Surface("farfield", 2) = {far()};
Physical Surface("symmetry", 3) = {sides()};  // the floor's columns slide in them
Physical Volume("fluid", 1) = {5};
