// snapcap: a spherical cap whose thickness tapers linearly towards the edge, symmetric
// about the midsurface rho = R: h(psi) = h (1 - (1 - taper) psi / theta), the faces at
// rho = R -/+ h(psi)/2 (splines through 4 points per element column), structured 9-node
// quadrilaterals (n_merid along the meridian, n_thick through the thickness, even). A
// general body, bound by examples/bodies/tapered_cap.toml; taper = 1 is the cap.
// Physical groups: surface "cap"; curves "axis" (psi = 0), "rim" (psi = theta), "top",
// "bottom"; points "pole" and "rim_mid" (the midsurface on the axis and at the edge).
// Usage: gmsh -2 -format msh41 -setnumber taper 0.6 tapered_cap.geo -o tapered.msh
DefineConstant[ R = 25, h = 1, theta = 0.8, taper = 0.6, n_thick = 2, n_merid = 48 ];

c = newp; Point(c) = {0, 0, 0};
np = 4 * n_merid;
For k In {0:np}
  psi = theta * k / np;
  hk = h * (1 - (1 - taper) * psi / theta);
  po[k] = newp; Point(po[k]) = {(R + hk/2)*Sin(psi), (R + hk/2)*Cos(psi), 0};
  pi[k] = newp; Point(pi[k]) = {(R - hk/2)*Sin(psi), (R - hk/2)*Cos(psi), 0};
EndFor
pm0 = newp; Point(pm0) = {0, R, 0};
pm1 = newp; Point(pm1) = {R*Sin(theta), R*Cos(theta), 0};

top = newl; Spline(top) = {po[]};
bottom = newl; Spline(bottom) = {pi[]};
mid = newl; Circle(mid) = {pm0, c, pm1};
ax_in = newl; Line(ax_in) = {pi[0], pm0};
ax_out = newl; Line(ax_out) = {pm0, po[0]};
rim_in = newl; Line(rim_in) = {pi[np], pm1};
rim_out = newl; Line(rim_out) = {pm1, po[np]};

l_in = newll; Curve Loop(l_in) = {bottom, rim_in, -mid, -ax_in};
s_in = news; Plane Surface(s_in) = {l_in};
l_out = newll; Curve Loop(l_out) = {mid, rim_out, -top, -ax_out};
s_out = news; Plane Surface(s_out) = {l_out};

Transfinite Curve{top, bottom, mid} = n_merid + 1;
Transfinite Curve{ax_in, ax_out, rim_in, rim_out} = n_thick/2 + 1;
Transfinite Surface{s_in} = {pi[0], pi[np], pm1, pm0};
Transfinite Surface{s_out} = {pm0, pm1, po[np], po[0]};
Recombine Surface{s_in, s_out};

Physical Surface("cap") = {s_in, s_out};
Physical Curve("axis") = {ax_in, ax_out};
Physical Curve("rim") = {rim_in, rim_out};
Physical Curve("top") = {top};
Physical Curve("bottom") = {bottom};
Physical Point("pole") = {pm0};
Physical Point("rim_mid") = {pm1};

Mesh.ElementOrder = 2;
Mesh.SecondOrderIncomplete = 0;
