// snapcap: the spherical cap section R - h/2 <= rho <= R + h/2, 0 <= psi <= theta, in
// the (r, z) half plane (z up, sphere centre at the origin), for the solid model.
// Parameters (override with gmsh -setnumber NAME VALUE):
//   R, h, theta          cap radius, thickness (mm), opening angle (rad)
//   config               0 full, 1 edge (active psi >= theta - theta_a), 2 bulk (psi <= theta_a)
//   theta_a              active region size (rad)
//   zeta_s, bilayer      layer interface at zeta = zeta_s (mm) when bilayer = 1
//   n_thick, n_merid     elements through the thickness and along the meridian
//   quads                1: 9-node quadrilaterals (transfinite, recombined); 0: 6-node triangles
//   incomplete           1: 8-node quadrilaterals instead of 9-node
// Physical groups (the naming convention snapcap reads):
//   surfaces "active", "passive" (and "outer", "inner" for a bilayer's layers);
//   curves "axis" (psi = 0), "inner_surface", "outer_surface", "edge" (psi = theta);
//   point "apex" (the midsurface on the axis, whose z is held).
// Usage: gmsh -2 -format msh41 -setnumber R 25 ... cap.geo -o cap.msh
DefineConstant[ R = 25, h = 1, theta = 0.8, config = 0, theta_a = 0.8, zeta_s = 0,
                bilayer = 0, n_thick = 2, n_merid = 40, quads = 1, incomplete = 0 ];

psis[] = {0};
psi_i = -1;
If (config == 1 && theta_a < theta)
  psi_i = theta - theta_a;
EndIf
If (config == 2 && theta_a < theta)
  psi_i = theta_a;
EndIf
If (psi_i > 0)
  psis[] += {psi_i};
EndIf
psis[] += {theta};

zetas[] = {-h/2};
If (bilayer == 1 && zeta_s > -h/2 && zeta_s < 0)
  zetas[] += {zeta_s};
EndIf
zetas[] += {0};
If (bilayer == 1 && zeta_s > 0 && zeta_s < h/2)
  zetas[] += {zeta_s};
EndIf
zetas[] += {h/2};
np = #psis[];
nz = #zetas[];

centre = newp;
Point(centre) = {0, 0, 0};
For i In {0:np-1}
  For j In {0:nz-1}
    rho = R + zetas[j];
    pt[i*nz+j] = newp;
    Point(pt[i*nz+j]) = {rho*Sin(psis[i]), rho*Cos(psis[i]), 0};
  EndFor
EndFor

// Radial lines rad[i*nz+j]: (i, j) -> (i, j+1); arcs arc[i*nz+j]: (i, j) -> (i+1, j).
For i In {0:np-1}
  For j In {0:nz-2}
    rad[i*nz+j] = newl;
    Line(rad[i*nz+j]) = {pt[i*nz+j], pt[i*nz+j+1]};
    nt = Round(n_thick*(zetas[j+1]-zetas[j])/h);
    If (nt < 1)
      nt = 1;
    EndIf
    Transfinite Curve{rad[i*nz+j]} = nt + 1;
  EndFor
EndFor
For i In {0:np-2}
  nm = Round(n_merid*(psis[i+1]-psis[i])/theta);
  If (nm < 1)
    nm = 1;
  EndIf
  For j In {0:nz-1}
    arc[i*nz+j] = newl;
    Circle(arc[i*nz+j]) = {pt[i*nz+j], centre, pt[(i+1)*nz+j]};
    Transfinite Curve{arc[i*nz+j]} = nm + 1;
  EndFor
EndFor

active[] = {};
passive[] = {};
outer[] = {};
inner[] = {};
For i In {0:np-2}
  For j In {0:nz-2}
    loop = newll;
    Curve Loop(loop) = {arc[i*nz+j], rad[(i+1)*nz+j], -arc[i*nz+j+1], -rad[i*nz+j]};
    s = news;
    Plane Surface(s) = {loop};
    Transfinite Surface{s};
    If (quads == 1)
      Recombine Surface{s};
    EndIf
    is_active = 1;
    If (config == 1 && psi_i > 0 && i == 0)
      is_active = 0;
    EndIf
    If (config == 2 && psi_i > 0 && i == 1)
      is_active = 0;
    EndIf
    If (is_active == 1)
      active[] += {s};
    Else
      passive[] += {s};
    EndIf
    If (zetas[j] >= zeta_s)
      outer[] += {s};
    Else
      inner[] += {s};
    EndIf
  EndFor
EndFor

Physical Surface("active", 1) = {active[]};
If (#passive[] > 0)
  Physical Surface("passive", 2) = {passive[]};
EndIf
If (bilayer == 1)
  Physical Surface("outer", 3) = {outer[]};
  Physical Surface("inner", 4) = {inner[]};
EndIf
axis[] = {};
For j In {0:nz-2}
  axis[] += {rad[j]};
EndFor
edge[] = {};
For j In {0:nz-2}
  edge[] += {rad[(np-1)*nz+j]};
EndFor
in_s[] = {};
out_s[] = {};
For i In {0:np-2}
  in_s[] += {arc[i*nz]};
  out_s[] += {arc[i*nz+nz-1]};
EndFor
Physical Curve("axis", 11) = {axis[]};
Physical Curve("edge", 12) = {edge[]};
Physical Curve("inner_surface", 13) = {in_s[]};
Physical Curve("outer_surface", 14) = {out_s[]};
For j In {0:nz-1}
  If (zetas[j] == 0)
    Physical Point("apex", 21) = {pt[j]};
  EndIf
EndFor

Mesh.ElementOrder = 2;
Mesh.SecondOrderIncomplete = incomplete;
