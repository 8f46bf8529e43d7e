// Layer benchmark case: a sphere (radius R, wall, physical surface 7 "sphere")
// in a box [-L, L]^3 (physical surface 1 "farfield"), built-in kernel so that
// gmsh's boundary-layer extrusion can run on the same wall (peer = 1).
//   gmsh -3 sphere_box.geo -setnumber hs 0.012 -o sphere.msh -format msh41
//   gmsh -3 sphere_box.geo -setnumber peer 1 -setnumber nl 10 -setnumber h0 1e-4 -setnumber r 1.2 ...
// hs: mesh size on the sphere, hf: on the box. peer = 1 extrudes nl layers
// of prisms (heights h0 r^k) outward from the sphere mesh, then tet-meshes
// the rest of the box; peer = 2 makes the layers only. The sphere construction is Gmsh tutorial t5's.
DefineConstant[ R = 0.5, L = 4, hs = 0.012, hf = 1.0, peer = 0, nl = 10, h0 = 1e-4, r = 1.2 ];

p1 = newp; Point(p1) = {0, 0, 0, hs};
p2 = newp; Point(p2) = {R, 0, 0, hs};
p3 = newp; Point(p3) = {0, R, 0, hs};
p4 = newp; Point(p4) = {0, 0, R, hs};
p5 = newp; Point(p5) = {-R, 0, 0, hs};
p6 = newp; Point(p6) = {0, -R, 0, hs};
p7 = newp; Point(p7) = {0, 0, -R, hs};
c1 = newc; Circle(c1) = {p2, p1, p7};
c2 = newc; Circle(c2) = {p7, p1, p5};
c3 = newc; Circle(c3) = {p5, p1, p4};
c4 = newc; Circle(c4) = {p4, p1, p2};
c5 = newc; Circle(c5) = {p2, p1, p3};
c6 = newc; Circle(c6) = {p3, p1, p5};
c7 = newc; Circle(c7) = {p5, p1, p6};
c8 = newc; Circle(c8) = {p6, p1, p2};
c9 = newc; Circle(c9) = {p7, p1, p3};
c10 = newc; Circle(c10) = {p3, p1, p4};
c11 = newc; Circle(c11) = {p4, p1, p6};
c12 = newc; Circle(c12) = {p6, p1, p7};
l1 = newll; Curve Loop(l1) = {c5, c10, c4};
l2 = newll; Curve Loop(l2) = {c9, -c5, c1};
l3 = newll; Curve Loop(l3) = {c12, -c8, -c1};
l4 = newll; Curve Loop(l4) = {c8, -c4, c11};
l5 = newll; Curve Loop(l5) = {-c10, c6, c3};
l6 = newll; Curve Loop(l6) = {-c11, -c3, c7};
l7 = newll; Curve Loop(l7) = {-c2, -c7, -c12};
l8 = newll; Curve Loop(l8) = {-c6, -c9, c2};
sph[] = {};
loops[] = {l1, l2, l3, l4, l5, l6, l7, l8};
For k In {0:7}
  s = newreg; Surface(s) = {loops[k]};
  sph[] += s;
EndFor

// The box.
b1 = newp; Point(b1) = {-L, -L, -L, hf};
Point(b1 + 1) = {L, -L, -L, hf};
Point(b1 + 2) = {L, L, -L, hf};
Point(b1 + 3) = {-L, L, -L, hf};
Point(b1 + 4) = {-L, -L, L, hf};
Point(b1 + 5) = {L, -L, L, hf};
Point(b1 + 6) = {L, L, L, hf};
Point(b1 + 7) = {-L, L, L, hf};
e = newc;
Line(e) = {b1, b1 + 1}; Line(e + 1) = {b1 + 1, b1 + 2}; Line(e + 2) = {b1 + 2, b1 + 3}; Line(e + 3) = {b1 + 3, b1};
Line(e + 4) = {b1 + 4, b1 + 5}; Line(e + 5) = {b1 + 5, b1 + 6}; Line(e + 6) = {b1 + 6, b1 + 7}; Line(e + 7) = {b1 + 7, b1 + 4};
Line(e + 8) = {b1, b1 + 4}; Line(e + 9) = {b1 + 1, b1 + 5}; Line(e + 10) = {b1 + 2, b1 + 6}; Line(e + 11) = {b1 + 3, b1 + 7};
q0 = newll; Curve Loop(q0) = {-(e + 3), -(e + 2), -(e + 1), -e};  // all box faces face outward
q1 = newll; Curve Loop(q1) = {e + 4, e + 5, e + 6, e + 7};
q2 = newll; Curve Loop(q2) = {e, e + 9, -(e + 4), -(e + 8)};
q3 = newll; Curve Loop(q3) = {e + 1, e + 10, -(e + 5), -(e + 9)};
q4 = newll; Curve Loop(q4) = {e + 2, e + 11, -(e + 6), -(e + 10)};
q5 = newll; Curve Loop(q5) = {e + 3, e + 8, -(e + 7), -(e + 11)};
qs[] = {q0, q1, q2, q3, q4, q5};
box[] = {};
For k In {0:5}
  s = newreg; Plane Surface(s) = {qs[k]};
  box[] += s;
EndFor
outer = newsl; Surface Loop(outer) = {box[]};

If (peer == 0)
  // The patches face out of the sphere (the extrusion direction below);
  // the wall triangles of the fluid mesh must face out of the fluid.
  ReverseMesh Surface{sph[]};
  inner = newsl; Surface Loop(inner) = {sph[]};
  vol = newv; Volume(vol) = {outer, inner};
  Physical Surface("sphere", 7) = {sph[]};
  Physical Surface("farfield", 1) = {box[]};
  Physical Volume("fluid", 1) = {vol};
Else
  // Boundary-layer extrusion along the sphere mesh normals: nl layers, one
  // element each, cumulative heights h0 (1 + r + ... + r^k).
  ones[] = {};
  heights[] = {};
  t = 0;
  For k In {0:nl - 1}
    ones[] += 1;
    t += h0 * r^k;
    heights[] += t;
  EndFor
  Geometry.ExtrudeReturnLateralEntities = 0;
  ext[] = Extrude{ Surface{sph[]}; Layers{ones[], heights[]}; Recombine; };
  top[] = {};
  lay[] = {};
  For k In {0:7}
    top[] += ext[2 * k];
    lay[] += ext[2 * k + 1];
  EndFor
  Physical Surface("sphere", 7) = {sph[]};
  Physical Volume("layers", 2) = {lay[]};
  If (peer == 1)  // peer = 2: the layers alone (to time the extrusion)
    inner = newsl; Surface Loop(inner) = {top[]};
    vol = newv; Volume(vol) = {outer, inner};
    Physical Surface("farfield", 1) = {box[]};
    Physical Volume("fluid", 1) = {vol};
  EndIf
EndIf
