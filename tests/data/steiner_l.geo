// L-shaped prism: domain y>0 or x<0 inside [-1,1]x[-1,1]x[0,0.6]
SetFactory("OpenCASCADE");
Box(1) = {-1,-1,0, 2,2,0.6};
Box(2) = {0,-1,0, 1,1,0.6};
BooleanDifference(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };
Mesh.CharacteristicLengthMax = 0.3;
Mesh.CharacteristicLengthMin = 0.3;
