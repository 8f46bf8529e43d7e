// Unit box with physical surfaces, a physical volume, a physical curve and a
// physical point (skipped by the reader). Used by tests/io/msh_test.cpp.
SetFactory("Built-in");
lc = 0.5;
Point(1) = {0, 0, 0, lc}; Point(2) = {1, 0, 0, lc};
Point(3) = {1, 1, 0, lc}; Point(4) = {0, 1, 0, lc};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
out[] = Extrude {0, 0, 1} { Surface{1}; };
// out[0] = top, out[1] = volume, out[2..5] = sides
Physical Surface("bottom", 11) = {1};
Physical Surface("top", 12) = {out[0]};
Physical Surface(13) = {out[2], out[3], out[4], out[5]};
Physical Volume("solid", 21) = {out[1]};
Physical Curve("edge", 31) = {1};
Physical Point("corner", 41) = {1};
