//! The spherical cap as a solid (MODEL.md section 4): its section meshed by the built-in
//! mesher, materials and growth by region, and the observables measured on the midsurface.
//!
//! Stimuli, with zeta = rho - R:
//! - `Gradient`: g = 1 - kappa zeta in the active region (the path parameter is kappa);
//!   in the thin limit exactly the shell's natural-curvature stimulus.
//! - `Bilayer`: in the active region the outer layer (zeta > split) grows by g = 1 - eps,
//!   the inner by g = 1 + eps, each with its own modulus (the path parameter is eps); its
//!   kappa is that of the free bilayer plate (Timoshenko's bimetal formula, biaxial moduli).

use crate::loads::PressureKind;
use crate::material::NeoHookean;
use crate::mesh::{CapMeshSpec, Mesh, Region};
use crate::model::{
    Affine, BodySpec, Boundary, BoundaryLoad, LoadKind, LoadPath, SolidError, SolidModel,
};

/// Where the stimulus acts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ActiveRegion {
    Edge,
    Bulk,
    Full,
}

/// How the growth realises the stimulus.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stimulus {
    Gradient,
    Bilayer {
        /// Thickness fraction of the outer layer, in (0, 1).
        outer_fraction: f64,
        /// Moduli of the outer and inner layers (MPa).
        e_outer: f64,
        e_inner: f64,
    },
}

/// How the cap's edge face is supported (the pole's axis condition u_r = 0 always holds).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Support {
    /// The edge free; u_z = 0 at the apex removes the rigid translation.
    #[default]
    Free,
    /// The edge face's midsurface node (rho = R, psi = theta) held in r and z, the face
    /// free to turn about it: the shell's hinge (edge position held, rotation free) at
    /// the point the shell's meridian is. Holding the whole face in r only, or a corner,
    /// would add a membrane restraint or move the hinge off the midsurface by h/2.
    Hinged,
    /// Every node of the edge face held in r and z: the shell's clamp (position and
    /// tangent held) for a face that also cannot warp.
    Clamped,
}

/// Which face of the cap carries a pressure.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Surface {
    /// rho = R + h/2 (the pressure pushes towards the sphere's centre).
    #[default]
    Outer,
    /// rho = R - h/2 (the pressure pushes away from it).
    Inner,
}

/// How a cap is held and loaded beyond the stimulus: its edge support, the surfaces that
/// carry a pressure or an edge moment (their values follow [`SolidModel::load_path`]),
/// and the stimulus' shape over the active region.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CapLoading {
    pub support: Support,
    /// The face a pressure acts on and how it acts; None: no pressure surface.
    pub pressure: Option<(Surface, PressureKind)>,
    /// Whether the edge face carries an edge moment (per unit length of the midsurface's
    /// edge circle, 2 pi R sin(theta) M in all, as for the shell).
    pub edge_moment: bool,
    /// The stimulus' shape: (psi, factor) points, piecewise linear in psi and constant
    /// beyond its ends; the growth pattern dg is multiplied by factor(psi) of each point
    /// (the shell's kappa(psi) = kappa factor(psi)).
    pub profile: Option<Vec<(f64, f64)>>,
}

impl CapLoading {
    /// The stimulus shape factor at psi (1 without a profile).
    pub fn profile_factor(&self, psi: f64) -> f64 {
        let Some(p) = &self.profile else { return 1.0 };
        if psi <= p[0].0 {
            return p[0].1;
        }
        for w in p.windows(2) {
            let ((x0, y0), (x1, y1)) = (w[0], w[1]);
            if psi <= x1 {
                return y0 + (y1 - y0) * (psi - x0) / (x1 - x0);
            }
        }
        p[p.len() - 1].1
    }
}

/// A cap solved by the solid model.
#[derive(Clone, Debug, PartialEq)]
pub struct SolidCapParams {
    pub radius: f64,
    pub h: f64,
    pub theta: f64,
    pub config: ActiveRegion,
    pub theta_a: f64,
    pub nu: f64,
    pub e_active: f64,
    pub e_passive: f64,
    pub stimulus: Stimulus,
    pub n_thick: usize,
    pub n_merid: usize,
    pub grading: f64,
}

impl SolidCapParams {
    /// The reference cap (R = 25, h = 1, theta = 0.8, nu = 0.5), fully active, gradient.
    pub fn reference_cap() -> Self {
        SolidCapParams {
            radius: 25.0,
            h: 1.0,
            theta: 0.8,
            config: ActiveRegion::Full,
            theta_a: 0.8,
            nu: 0.5,
            e_active: 1.0,
            e_passive: 1.0,
            stimulus: Stimulus::Gradient,
            n_thick: 2,
            n_merid: 40,
            grading: 4.0,
        }
    }

    /// Colatitude of the active/passive interface, if any.
    pub fn interface_psi(&self) -> Option<f64> {
        if self.config == ActiveRegion::Full || self.theta_a >= self.theta {
            return None;
        }
        Some(match self.config {
            ActiveRegion::Edge => self.theta - self.theta_a,
            _ => self.theta_a,
        })
    }

    fn is_active(&self, psi: f64) -> bool {
        match self.config {
            ActiveRegion::Full => true,
            ActiveRegion::Edge => psi >= self.theta - self.theta_a,
            ActiveRegion::Bulk => psi <= self.theta_a,
        }
    }

    /// zeta of the bilayer's layer interface (mm).
    pub fn layer_zeta(&self) -> Option<f64> {
        match self.stimulus {
            Stimulus::Bilayer { outer_fraction, .. } => {
                Some(0.5 * self.h - outer_fraction * self.h)
            }
            Stimulus::Gradient => None,
        }
    }

    /// Natural curvature per unit path parameter: 1 for the gradient (the parameter is
    /// kappa); for the bilayer, kappa / eps of the free bilayer plate by Timoshenko's
    /// formula with biaxial moduli E/(1 - nu): for layers of thickness h1 (inner, strain
    /// +eps) and h2 (outer, -eps), mismatch 2 eps,
    /// kappa = 6 (2 eps) (1 + m)^2 / (h (3 (1 + m)^2 + (1 + m n)(m^2 + 1/(m n)))),
    /// m = h1/h2, n = E1/E2 (equal layers: kappa = 3 eps / h).
    pub fn kappa_per_parameter(&self) -> f64 {
        match self.stimulus {
            Stimulus::Gradient => 1.0,
            Stimulus::Bilayer {
                outer_fraction,
                e_outer,
                e_inner,
            } => {
                let m = (1.0 - outer_fraction) / outer_fraction;
                let n = e_inner / e_outer; // biaxial factors 1/(1 - nu) cancel for one nu
                6.0 * 2.0 * (1.0 + m).powi(2)
                    / (self.h * (3.0 * (1.0 + m).powi(2) + (1.0 + m * n) * (m * m + 1.0 / (m * n))))
            }
        }
    }
}

/// The supports and loaded surfaces of a cap (the naming convention's sets): u_r = 0 on
/// `axis`; u_z = 0 at `apex` for a free edge only (a supported edge holds the cap); the
/// edge support of [`Support`] (`edge_mid` is the midsurface node of the edge face); the
/// pressure on `outer_surface` or `inner_surface`; the edge moment on `edge`.
fn cap_boundary(
    mesh: &Mesh,
    loading: &CapLoading,
    edge_mid: usize,
    params: &SolidCapParams,
) -> Result<Boundary, SolidError> {
    let mut b = match loading.support {
        Support::Free => Boundary::axis_and_apex(mesh)?,
        _ => Boundary::axis(mesh)?,
    };
    match loading.support {
        Support::Free => {}
        Support::Hinged => b.held.push((edge_mid, [true, true])),
        Support::Clamped => b.hold_edges(mesh, "edge")?,
    }
    if let Some((surface, kind)) = loading.pressure {
        let name = match surface {
            Surface::Outer => "outer_surface",
            Surface::Inner => "inner_surface",
        };
        b.loads.push(BoundaryLoad {
            edges: name.into(),
            kind: LoadKind::Pressure(kind),
        });
    }
    if loading.edge_moment {
        b.loads.push(BoundaryLoad {
            edges: "edge".into(),
            kind: LoadKind::Couple {
                arm: params.radius * params.theta.sin(),
            },
        });
    }
    Ok(b)
}

/// The solid cap: the model and where its midsurface is.
pub struct SolidCap {
    pub params: SolidCapParams,
    pub loading: CapLoading,
    pub model: SolidModel,
    /// Midsurface nodes from the pole to the edge.
    pub midsurface: Vec<usize>,
    /// Index in `midsurface` of the interface, if any.
    pub interface: Option<usize>,
}

/// Observables on the midsurface (MODEL.md section 2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolidObservables {
    pub dbeta_out: f64,
    pub dbeta_in: Option<f64>,
    pub apex_deflection: f64,
}

/// How the cap section is meshed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GmshElements {
    Quad9,
    Quad8,
    Tri6,
}

/// The gmsh template of the cap section (meshes/cap.geo), embedded.
pub const CAP_GEO: &str = include_str!("../../meshes/cap.geo");

impl SolidCapParams {
    /// The `-setnumber` parameters of meshes/cap.geo for this cap.
    pub fn gmsh_numbers(&self, elements: GmshElements) -> Vec<(&'static str, f64)> {
        let config = match self.config {
            ActiveRegion::Full => 0.0,
            ActiveRegion::Edge => 1.0,
            ActiveRegion::Bulk => 2.0,
        };
        vec![
            ("R", self.radius),
            ("h", self.h),
            ("theta", self.theta),
            ("config", config),
            ("theta_a", self.theta_a),
            ("zeta_s", self.layer_zeta().unwrap_or(0.0)),
            (
                "bilayer",
                if self.layer_zeta().is_some() {
                    1.0
                } else {
                    0.0
                },
            ),
            ("n_thick", self.n_thick as f64),
            ("n_merid", self.n_merid as f64),
            (
                "quads",
                if elements == GmshElements::Tri6 {
                    0.0
                } else {
                    1.0
                },
            ),
            (
                "incomplete",
                if elements == GmshElements::Quad8 {
                    1.0
                } else {
                    0.0
                },
            ),
        ]
    }

    /// Meshes the cap with gmsh (the embedded template), in a temporary directory.
    pub fn gmsh_mesh(&self, elements: GmshElements) -> Result<Mesh, crate::gmsh::MeshError> {
        let dir = std::env::temp_dir().join(format!(
            "snapcap-gmsh-{}-{:?}",
            std::process::id(),
            std::thread::current().id()
        ));
        std::fs::create_dir_all(&dir).map_err(|e| crate::gmsh::MeshError::Io {
            path: dir.display().to_string(),
            message: e.to_string(),
        })?;
        let geo = dir.join("cap.geo");
        let msh = dir.join("cap.msh");
        std::fs::write(&geo, CAP_GEO).map_err(|e| crate::gmsh::MeshError::Io {
            path: geo.display().to_string(),
            message: e.to_string(),
        })?;
        crate::gmsh::run_gmsh(&geo, &self.gmsh_numbers(elements), &msh)?;
        let mesh = crate::gmsh::read_msh(&msh);
        let _ = std::fs::remove_dir_all(&dir);
        mesh
    }
}

impl SolidCap {
    /// The cap on the built-in structured mesh.
    pub fn new(params: SolidCapParams) -> Result<Self, SolidError> {
        Self::loaded(params, CapLoading::default(), None)
    }

    /// The cap on a given mesh of its section (see [`SolidCap::loaded`]).
    pub fn with_mesh(params: SolidCapParams, mesh: Mesh) -> Result<Self, SolidError> {
        Self::loaded(params, CapLoading::default(), Some(mesh))
    }

    /// The cap held and loaded as `loading` says, on `mesh` (following the naming
    /// convention of [`crate::mesh`]; the midsurface is found as the nodes at rho = R) or
    /// on the built-in structured mesh.
    pub fn loaded(
        params: SolidCapParams,
        loading: CapLoading,
        mesh: Option<Mesh>,
    ) -> Result<Self, SolidError> {
        let mesh = match mesh {
            Some(m) => m,
            None => Self::builtin_mesh(&params),
        };
        Self::build(params, loading, mesh)
    }

    fn builtin_mesh(params: &SolidCapParams) -> Mesh {
        let spec = CapMeshSpec {
            radius: params.radius,
            h: params.h,
            theta: params.theta,
            interface_psi: params.interface_psi(),
            layer_zeta: params.layer_zeta(),
            n_thick: params.n_thick,
            n_merid: params.n_merid,
            grading: params.grading,
        };
        spec.build(&|psi| params.is_active(psi))
    }

    fn build(params: SolidCapParams, loading: CapLoading, mesh: Mesh) -> Result<Self, SolidError> {
        let midsurface = match mesh.node_sets.get("midsurface") {
            Some(m) => m.clone(),
            None => {
                let tol = 1e-9 * params.radius;
                let rho = |n: usize| (mesh.nodes[n][0].powi(2) + mesh.nodes[n][1].powi(2)).sqrt();
                let psi = |n: usize| mesh.nodes[n][0].atan2(mesh.nodes[n][1]);
                let mut m: Vec<usize> = (0..mesh.nodes.len())
                    .filter(|&n| (rho(n) - params.radius).abs() < tol)
                    .collect();
                m.sort_by(|&a, &b| psi(a).partial_cmp(&psi(b)).unwrap());
                m
            }
        };
        let interface = params.interface_psi().and_then(|pi| {
            midsurface.iter().position(|&n| {
                let x = mesh.nodes[n];
                (x[0].atan2(x[1]) - pi).abs() < 1e-9
            })
        });
        let (nu, radius) = (params.nu, params.radius);
        let p2 = params.clone();
        let material = move |r: Region| {
            let e = match (p2.stimulus, r.active) {
                (
                    Stimulus::Bilayer {
                        e_outer, e_inner, ..
                    },
                    true,
                ) => {
                    if r.outer {
                        e_outer
                    } else {
                        e_inner
                    }
                }
                (_, true) => p2.e_active,
                (_, false) => p2.e_passive,
            };
            NeoHookean::from_young(e, nu)
        };
        let stim = params.stimulus;
        let shape = loading.clone();
        let growth = move |r: Region, x: [f64; 2]| {
            if !r.active {
                return 0.0;
            }
            shape.profile_factor(x[0].atan2(x[1]))
                * match stim {
                    Stimulus::Gradient => -((x[0] * x[0] + x[1] * x[1]).sqrt() - radius),
                    Stimulus::Bilayer { .. } => {
                        if r.outer {
                            -1.0
                        } else {
                            1.0
                        }
                    }
                }
        };
        let emax = params.e_active.max(params.e_passive);
        let body = BodySpec {
            material: &material,
            growth: &growth,
        };
        if midsurface.len() < 3 {
            // The mesh's own errors come first; then the missing midsurface, on which the
            // observables and the hinge are placed.
            let convention = Boundary::axis_and_apex(&mesh)?;
            SolidModel::new(mesh, &body, &convention, radius, emax)?;
            return Err(SolidError::NoMidsurface { radius });
        }
        let boundary = cap_boundary(&mesh, &loading, *midsurface.last().unwrap(), &params)?;
        let model = SolidModel::new(mesh, &body, &boundary, radius, emax)?;
        Ok(SolidCap {
            params,
            loading,
            model,
            midsurface,
            interface,
        })
    }

    /// A general body as a "cap" of parameters `params` (for the path's scales): no
    /// midsurface and no cap observables (the caller observes the body).
    pub fn from_model(params: SolidCapParams, model: SolidModel) -> Self {
        SolidCap {
            params,
            loading: CapLoading::default(),
            model,
            midsurface: Vec::new(),
            interface: None,
        }
    }

    /// The load path with growth s, pressure and edge moment as given (the loads the
    /// cap's [`CapLoading`] has; the others are ignored, being absent).
    pub fn load_path(&self, growth: Affine, pressure: Affine, edge_moment: Affine) -> LoadPath {
        let mut loads = Vec::new();
        if self.loading.pressure.is_some() {
            loads.push(pressure);
        }
        if self.loading.edge_moment {
            loads.push(edge_moment);
        }
        LoadPath { growth, loads }
    }

    /// Tangent angle phi of the midsurface at position `k` of `midsurface` (an element
    /// boundary), from the quadratic through the element's three midsurface nodes on its
    /// left (at the pole: on its right).
    fn tangent_angle(&self, u: &[f64], k: usize) -> f64 {
        let x = |j: usize| self.model.position(u, self.midsurface[j]);
        let (d_r, d_z) = if k >= 2 {
            let (a, b, c) = (x(k - 2), x(k - 1), x(k));
            (
                0.5 * a[0] - 2.0 * b[0] + 1.5 * c[0],
                0.5 * a[1] - 2.0 * b[1] + 1.5 * c[1],
            )
        } else {
            let (a, b, c) = (x(k), x(k + 1), x(k + 2));
            (
                -1.5 * a[0] + 2.0 * b[0] - 0.5 * c[0],
                -1.5 * a[1] + 2.0 * b[1] - 0.5 * c[1],
            )
        };
        (-d_z).atan2(d_r)
    }

    /// Midsurface observables of state `u`: edge and interface rotations, apex deflection.
    pub fn observe(&self, u: &[f64]) -> SolidObservables {
        let last = self.midsurface.len() - 1;
        // Unwrap the edge angle along the midsurface, so rotations beyond pi stay continuous.
        let mut phi = 0.0;
        for k in (2..=last).step_by(2) {
            let raw = self.tangent_angle(u, k);
            phi = raw + std::f64::consts::TAU * ((phi - raw) / std::f64::consts::TAU).round();
        }
        let p = &self.params;
        let apex = self.model.position(u, self.midsurface[0]);
        let edge = self.model.position(u, self.midsurface[last]);
        let h0 = p.radius * (1.0 - p.theta.cos());
        SolidObservables {
            dbeta_out: p.theta - phi,
            dbeta_in: self
                .interface
                .map(|k| p.interface_psi().unwrap() - self.tangent_angle(u, k)),
            apex_deflection: h0 - (apex[1] - edge[1]),
        }
    }

    /// Self-contact of the midsurface (axis reached or self-crossing), as for the shell.
    pub fn self_contact(&self, u: &[f64]) -> Option<String> {
        let pts: Vec<[f64; 2]> = self
            .midsurface
            .iter()
            .map(|&n| self.model.position(u, n))
            .collect();
        let tol = 1e-9 * self.params.radius;
        if let Some(k) = (1..pts.len()).find(|&k| pts[k][0] <= tol) {
            return Some(format!(
                "the midsurface reaches the axis at node {k} of the meridian"
            ));
        }
        let cross = |a0: [f64; 2], a1: [f64; 2], b0: [f64; 2], b1: [f64; 2]| {
            let o = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
                (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
            };
            o(b0, b1, a0) * o(b0, b1, a1) < 0.0 && o(a0, a1, b0) * o(a0, a1, b1) < 0.0
        };
        for i in 0..pts.len() - 1 {
            for j in i + 2..pts.len() - 1 {
                if cross(pts[i], pts[i + 1], pts[j], pts[j + 1]) {
                    return Some("the midsurface crosses itself".into());
                }
            }
        }
        None
    }
}
