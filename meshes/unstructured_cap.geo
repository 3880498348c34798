// snapcap: a spherical cap section R - h/2 <= rho <= R + h/2, 0 <= psi <= theta, meshed
// unstructured: Frontal-Delaunay 6-node triangles, finer towards the edge (the bending
// boundary layer, width ~ sqrt(R h)). A general body: its physical groups are bound by
// the case file (examples/bodies/unstructured_cap.toml), not by the cap's convention.
// Parameters: R, h, theta (mm, mm, rad); lc (element size in the bulk, mm); lc_edge (at
// the edge face).
// Physical groups: surface "shell"; curves "symmetry_axis" (psi = 0), "rim" (the edge
// face psi = theta), "top" (rho = R + h/2), "bottom" (rho = R - h/2); point "pole" (the
// midsurface on the axis).
// Usage: gmsh -2 -format msh41 -setnumber lc 0.25 unstructured_cap.geo -o cap.msh
DefineConstant[ R = 25, h = 1, theta = 0.8, lc = 0.35, lc_edge = 0.15 ];

c = newp; Point(c) = {0, 0, 0};
p1 = newp; Point(p1) = {0, R - h/2, 0, lc};
p2 = newp; Point(p2) = {0, R, 0, lc};
p3 = newp; Point(p3) = {0, R + h/2, 0, lc};
p4 = newp; Point(p4) = {(R + h/2)*Sin(theta), (R + h/2)*Cos(theta), 0, lc_edge};
p5 = newp; Point(p5) = {(R - h/2)*Sin(theta), (R - h/2)*Cos(theta), 0, lc_edge};

a1 = newl; Line(a1) = {p1, p2};
a2 = newl; Line(a2) = {p2, p3};
top = newl; Circle(top) = {p3, c, p4};
rim = newl; Line(rim) = {p4, p5};
bottom = newl; Circle(bottom) = {p5, c, p1};
loop = newll; Curve Loop(loop) = {a1, a2, top, rim, bottom};
s = news; Plane Surface(s) = {loop};

// Finer towards the edge face.
Field[1] = Distance;
Field[1].CurvesList = {rim};
Field[2] = Threshold;
Field[2].InField = 1;
Field[2].SizeMin = lc_edge;
Field[2].SizeMax = lc;
Field[2].DistMin = 0;
Field[2].DistMax = 3 * Sqrt(R * h);
Background Field = 2;
Mesh.MeshSizeExtendFromBoundary = 0;

Physical Surface("shell") = {s};
Physical Curve("symmetry_axis") = {a1, a2};
Physical Curve("rim") = {rim};
Physical Curve("top") = {top};
Physical Curve("bottom") = {bottom};
Physical Point("pole") = {p2};

Mesh.Algorithm = 6;
Mesh.ElementOrder = 2;
