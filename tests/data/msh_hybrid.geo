// Prism layer (triangles extruded with Layers + Recombine) next to a tet
// block that must conform to the prisms' quad faces (pyramids).
SetFactory("Built-in");
lc = 0.4;
Point(1) = {0, 0, 0, lc}; Point(2) = {1, 0, 0, lc};
Point(3) = {1, 1, 0, lc}; Point(4) = {0, 1, 0, lc};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
lay[] = Extrude {0, 0, 0.3} { Surface{1}; Layers{3}; Recombine; };
// lay[0] = top, lay[1] = volume, lay[2..5] = sides (quads)
// Unstructured block on the layer's y=1 side: its tets meet quads there.
blk[] = Extrude {0, 1, 0} { Surface{lay[4]}; };
Physical Surface("wall", 1) = {1};
Physical Surface("outer", 2) = {lay[0], lay[2], lay[3], lay[5]};
Physical Surface(3) = {blk[0], blk[2], blk[3], blk[4], blk[5]};
Physical Volume("layer", 10) = {lay[1]};
Physical Volume("block", 20) = {blk[1]};
