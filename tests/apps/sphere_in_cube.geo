// A small curved-wall case for the CLI tests: a cube with a spherical hole.
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
Sphere(2) = {0.5, 0.5, 0.5, 0.25};
BooleanDifference(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };
Mesh.CharacteristicLengthMax = 0.2;
Physical Volume("fluid", 1) = {3};
Physical Surface("boundary", 1) = Surface{:};
