// snapcap: the spherical cap section R - h/2 <= rho <= R + h/2, 0 <= psi <= theta, in
// the (r, z) half plane (z up, sphere centre at the origin), for the solid model.
// Parameters (override with gmsh -setnumber NAME VALUE):
//   R, h, theta          cap radius, thickness (mm), opening angle (rad)
//   config               0 full, 1 edge (active psi >= theta - theta_a), 2 bulk (psi <= theta_a)
//   theta_a              active region size (rad)
//   n_za, za_1..za_8     a laminate's layer interfaces in the active region (zeta, mm,
//                        ascending from the inner face; n_za of them, at most 8)
//   n_zp, zp_1..zp_8     the same for the passive region's laminate
//   n_thick, n_merid     elements through the thickness and along the meridian
//   quads                1: 9-node quadrilaterals (transfinite, recombined); 0: 6-node triangles
//   incomplete           1: 8-node quadrilaterals instead of 9-node
// Physical groups (the naming convention snapcap reads):
//   surfaces "active", "passive" (and "layer_1", "layer_2", ... of the active laminate,
//   from the inner face outwards, "passive_layer_1", ... of the passive one);
//   curves "axis" (psi = 0), "inner_surface", "outer_surface", "edge" (psi = theta);
//   point "apex" (the midsurface on the axis, whose z is held).
// Usage: gmsh -2 -format msh41 -setnumber R 25 ... cap.geo -o cap.msh
DefineConstant[ R = 25, h = 1, theta = 0.8, config = 0, theta_a = 0.8,
                n_thick = 2, n_merid = 40, quads = 1, incomplete = 0,
                n_za = 0, za_1 = 0, za_2 = 0, za_3 = 0, za_4 = 0,
                za_5 = 0, za_6 = 0, za_7 = 0, za_8 = 0,
                n_zp = 0, zp_1 = 0, zp_2 = 0, zp_3 = 0, zp_4 = 0,
                zp_5 = 0, zp_6 = 0, zp_7 = 0, zp_8 = 0 ];
za_all[] = {za_1, za_2, za_3, za_4, za_5, za_6, za_7, za_8};
zp_all[] = {zp_1, zp_2, zp_3, zp_4, zp_5, zp_6, zp_7, zp_8};
za[] = {};
For k In {1:n_za}
  za[] += {za_all[k-1]};
EndFor
zp[] = {};
For k In {1:n_zp}
  zp[] += {zp_all[k-1]};
EndFor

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

// The cuts through the thickness: both faces, the midsurface and every layer interface,
// sorted, each once.
cuts[] = {-h/2, 0, h/2};
cuts[] += za[];
cuts[] += zp[];
cuts[] = Unique(cuts[]); // sorted, duplicates removed
zetas[] = {};
For k In {0:#cuts[]-1}
  If (cuts[k] >= -h/2 && cuts[k] <= h/2)
    If (#zetas[] == 0)
      zetas[] += {cuts[k]};
    ElseIf (cuts[k] - zetas[#zetas[]-1] > 1e-9*h)
      zetas[] += {cuts[k]};
    EndIf
  EndIf
EndFor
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
// The surfaces of each layer, by their layer number (1 = the innermost).
lay_s[] = {};
lay_k[] = {};
play_s[] = {};
play_k[] = {};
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
    zmid = 0.5*(zetas[j] + zetas[j+1]);
    If (is_active == 1)
      active[] += {s};
      k = 1;
      For q In {1:n_za}
        If (zmid > za[q-1])
          k = q + 1;
        EndIf
      EndFor
      lay_s[] += {s};
      lay_k[] += {k};
    Else
      passive[] += {s};
      k = 1;
      For q In {1:n_zp}
        If (zmid > zp[q-1])
          k = q + 1;
        EndIf
      EndFor
      play_s[] += {s};
      play_k[] += {k};
    EndIf
  EndFor
EndFor

Physical Surface("active", 1) = {active[]};
If (#passive[] > 0)
  Physical Surface("passive", 2) = {passive[]};
EndIf
If (n_za > 0)
  For k In {1:n_za+1}
    sel[] = {};
    For q In {0:#lay_s[]-1}
      If (lay_k[q] == k)
        sel[] += {lay_s[q]};
      EndIf
    EndFor
    Physical Surface(Sprintf("layer_%g", k), 100 + k) = {sel[]};
  EndFor
EndIf
If (n_zp > 0 && #play_s[] > 0)
  For k In {1:n_zp+1}
    sel[] = {};
    For q In {0:#play_s[]-1}
      If (play_k[q] == k)
        sel[] += {play_s[q]};
      EndIf
    EndFor
    Physical Surface(Sprintf("passive_layer_%g", k), 200 + k) = {sel[]};
  EndFor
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
