// Saddle corner: a polyhedral body with a vertex V (the origin) where no
// single direction sees all incident faces (the paper's F117 corners).
// The body is the union of the cones from V over four spherical triangles
// that tile a region S of the unit sphere bounded by the link P1..P6; the
// link winds so that the normals of the six star faces (V, Pi, Pi+1)
// surround the origin (0 in their convex hull: empty visibility cone).
// Each cone is the tet (V, Pa, Pb, Pc); the body's boundary is the six star
// faces and the four outer triangles. Far field: the box [-3,3]^3.
// Note: a vertex where three planes meet (any box union, an L-shaped body)
// always has a visible direction; a saddle needs four or more face planes.
SetFactory("Built-in");
DefineConstant[ h = {0.3, Name "wall size"}, H = {1.5, Name "far-field size"},
                zs = {1, Name "z scale of the link (below 1: flatter)"} ];
Point(1) = {0, 0, 0, h};               // V, the saddle vertex
Point(2) = {-0.542, 0.073, -0.837 * zs, h};  // P1
Point(3) = {0.288, 0.799, -0.529 * zs, h};   // P2
Point(4) = {-0.153, 0.957, 0.247 * zs, h};   // P3
Point(5) = {0.056, -0.996, -0.073 * zs, h};  // P4
Point(6) = {0.504, 0.789, 0.352 * zs, h};    // P5
Point(7) = {-0.286, -0.338, -0.897 * zs, h}; // P6
// spokes V-Pi
Line(1) = {1, 2}; Line(2) = {1, 3}; Line(3) = {1, 4};
Line(4) = {1, 5}; Line(5) = {1, 6}; Line(6) = {1, 7};
// link P1..P6
Line(7) = {2, 3}; Line(8) = {3, 4}; Line(9) = {4, 5};
Line(10) = {5, 6}; Line(11) = {6, 7}; Line(12) = {7, 2};
// diagonals of the outer triangles (P3,P5), (P2,P5), (P2,P6)
Line(13) = {4, 6}; Line(14) = {3, 6}; Line(15) = {3, 7};
// star faces (V, Pi, Pi+1)
Curve Loop(1) = {1, 7, -2};  Plane Surface(1) = {1};
Curve Loop(2) = {2, 8, -3};  Plane Surface(2) = {2};
Curve Loop(3) = {3, 9, -4};  Plane Surface(3) = {3};
Curve Loop(4) = {4, 10, -5}; Plane Surface(4) = {4};
Curve Loop(5) = {5, 11, -6}; Plane Surface(5) = {5};
Curve Loop(6) = {6, 12, -1}; Plane Surface(6) = {6};
// outer triangles (P3,P4,P5), (P2,P3,P5), (P2,P5,P6), (P1,P2,P6)
Curve Loop(7) = {9, 10, -13};  Plane Surface(7) = {7};
Curve Loop(8) = {8, 13, -14};  Plane Surface(8) = {8};
Curve Loop(9) = {14, 11, -15}; Plane Surface(9) = {9};
Curve Loop(10) = {7, 15, 12};  Plane Surface(10) = {10};
Surface Loop(1) = {1:10};
// far-field box
Point(11) = {-3, -3, -3, H}; Point(12) = {3, -3, -3, H};
Point(13) = {3, 3, -3, H};   Point(14) = {-3, 3, -3, H};
Point(15) = {-3, -3, 3, H};  Point(16) = {3, -3, 3, H};
Point(17) = {3, 3, 3, H};    Point(18) = {-3, 3, 3, H};
Line(21) = {11, 12}; Line(22) = {12, 13}; Line(23) = {13, 14}; Line(24) = {14, 11};
Line(25) = {15, 16}; Line(26) = {16, 17}; Line(27) = {17, 18}; Line(28) = {18, 15};
Line(29) = {11, 15}; Line(30) = {12, 16}; Line(31) = {13, 17}; Line(32) = {14, 18};
Curve Loop(21) = {21, 22, 23, 24};   Plane Surface(21) = {21};
Curve Loop(22) = {25, 26, 27, 28};   Plane Surface(22) = {22};
Curve Loop(23) = {21, 30, -25, -29}; Plane Surface(23) = {23};
Curve Loop(24) = {22, 31, -26, -30}; Plane Surface(24) = {24};
Curve Loop(25) = {23, 32, -27, -31}; Plane Surface(25) = {25};
Curve Loop(26) = {24, 29, -28, -32}; Plane Surface(26) = {26};
Surface Loop(2) = {21:26};
Volume(1) = {2, 1};
Physical Surface("wall", 1) = {1:10};
Physical Surface("farfield", 2) = {21:26};
Physical Volume("fluid", 1) = {1};
