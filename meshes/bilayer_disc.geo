// snapcap: a flat bilayer disc 0 <= r <= a, 0 <= z <= h (the axis r = 0), the layer
// interface at z = h (1 - outer_fraction): the experiments' pink layer (top) on the green
// (bottom). Structured 9-node quadrilaterals, graded towards the rim. A general body,
// bound by examples/bodies/bilayer_disc.toml (eigenstrains -1 in "pink", +1 in "green":
// the path parameter is the mismatch eps, and the free disc curls with Timoshenko's
// bimetal curvature).
// Physical groups: surfaces "pink", "green"; curves "axis", "rim", "top", "bottom",
// "interface"; point "centre" (the axis on the interface).
// Usage: gmsh -2 -format msh41 -setnumber a 20 bilayer_disc.geo -o disc.msh
DefineConstant[ a = 20, h = 1, outer_fraction = 0.5, n_r = 40, n_pink = 2, n_green = 2 ];

zs = h * (1 - outer_fraction);
p1 = newp; Point(p1) = {0, 0, 0};
p2 = newp; Point(p2) = {a, 0, 0};
p3 = newp; Point(p3) = {a, zs, 0};
p4 = newp; Point(p4) = {0, zs, 0};
p5 = newp; Point(p5) = {a, h, 0};
p6 = newp; Point(p6) = {0, h, 0};

bottom = newl; Line(bottom) = {p1, p2};
rim_g = newl; Line(rim_g) = {p2, p3};
iface = newl; Line(iface) = {p3, p4};
ax_g = newl; Line(ax_g) = {p4, p1};
rim_p = newl; Line(rim_p) = {p3, p5};
top = newl; Line(top) = {p5, p6};
ax_p = newl; Line(ax_p) = {p6, p4};

lg = newll; Curve Loop(lg) = {bottom, rim_g, iface, ax_g};
green = news; Plane Surface(green) = {lg};
lp = newll; Curve Loop(lp) = {-iface, rim_p, top, ax_p};
pink = news; Plane Surface(pink) = {lp};

Transfinite Curve{bottom, iface, top} = n_r + 1;
Transfinite Curve{rim_g, ax_g} = n_green + 1;
Transfinite Curve{rim_p, ax_p} = n_pink + 1;
Transfinite Surface{green};
Transfinite Surface{pink};
Recombine Surface{green, pink};

Physical Surface("pink") = {pink};
Physical Surface("green") = {green};
Physical Curve("axis") = {ax_g, ax_p};
Physical Curve("rim") = {rim_g, rim_p};
Physical Curve("top") = {top};
Physical Curve("bottom") = {bottom};
Physical Curve("interface") = {iface};
Physical Point("centre") = {p4};

Mesh.ElementOrder = 2;
Mesh.SecondOrderIncomplete = 0;
