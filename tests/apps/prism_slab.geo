// A slab of prisms (extruded triangles) for the CLI tests: hybrid elements.
Point(1) = {0, 0, 0, 0.34};
Point(2) = {1, 0, 0, 0.34};
Point(3) = {1, 1, 0, 0.34};
Point(4) = {0, 1, 0, 0.34};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
out[] = Extrude {0, 0, 0.3} { Surface{1}; Layers{3}; Recombine; };
Physical Volume("slab", 1) = {out[1]};
Physical Surface("bottom", 1) = {1};
Physical Surface("top", 2) = {out[0]};
Physical Surface("sides", 3) = {out[2], out[3], out[4], out[5]};
