//! Observables of a state (docs/MODEL.md §2) and the physical admissibility check.

use crate::hermite::hermite_basis;
use crate::model::ShellModel;

/// One sampled point of the deformed meridian.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeridianPoint {
    /// Reference arc length S (mm).
    pub s: f64,
    pub r: f64,
    pub z: f64,
    /// Tangent angle phi (rad), continuous along the meridian from phi = 0 at the pole.
    pub phi: f64,
    /// Meridional stretch lambda.
    pub lambda: f64,
}

/// The observables of docs/MODEL.md §2 at one state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observables {
    /// Edge rotation Phi0(L) - phi(L) (rad; theta - phi(L) on the sphere): positive as the
    /// edge curls up.
    pub dbeta_out: f64,
    /// Interface rotation Phi0(S_i) - phi(S_i) (rad; psi_i - phi on the sphere), if there
    /// is an interface.
    pub dbeta_in: Option<f64>,
    /// Apex deflection relative to the edge, H0 - H with H = z(0) - z(L) (mm): positive as
    /// the cap flattens, 2 H0 at the mirrored inversion.
    pub apex_deflection: f64,
}

impl ShellModel {
    /// The deformed meridian at `per_element` + 1 points per element (shared ends once).
    pub fn meridian(&self, u: &[f64], per_element: usize) -> Vec<MeridianPoint> {
        let per = per_element.max(1);
        let mut pts = Vec::with_capacity(self.n_elements() * per + 1);
        let mut phi_prev = 0.0;
        for e in 0..self.n_elements() {
            let a = self.element_dofs(e, u);
            let a0 = self.reference_dofs(e);
            let le = self.element_length(e);
            let s_a = self.nodes_s[e];
            let start = if e == 0 { 0 } else { 1 };
            for k in start..=per {
                let xi = k as f64 / per as f64;
                let b = hermite_basis(xi, le);
                let dot = |c: &[f64; 4], a: &crate::element::Vec8, off: usize| {
                    c[0] * a[off] + c[1] * a[off + 1] + c[2] * a[off + 4] + c[3] * a[off + 5]
                };
                let (r, z) = (dot(&b.n, &a, 0), dot(&b.n, &a, 2));
                let (rs, zs) = (dot(&b.d1, &a, 0) / le, dot(&b.d1, &a, 2) / le);
                // The stretch against the reference's |X'| (1 on the sphere).
                let j0 = dot(&b.d1, &a0, 0).hypot(dot(&b.d1, &a0, 2)) / le;
                let raw = (-zs).atan2(rs);
                let phi = unwrap(raw, phi_prev);
                phi_prev = phi;
                pts.push(MeridianPoint {
                    s: s_a + xi * le,
                    r,
                    z,
                    phi,
                    lambda: (rs * rs + zs * zs).sqrt() / j0,
                });
            }
        }
        pts
    }

    /// Observables of state `u`, measured from the reference cap (docs/MODEL.md §2: its
    /// tangent angles and height are the sphere's theta, psi_i and R (1 - cos theta)
    /// without an imperfection).
    pub fn observe(&self, u: &[f64]) -> Observables {
        let m = self.meridian(u, 2);
        let last = m.last().unwrap();
        let first = m[0];
        let dbeta_in = self.interface_node.map(|i| {
            let s_i = self.nodes_s[i];
            let phi = m
                .iter()
                .find(|p| p.s == s_i)
                .map(|p| p.phi)
                .expect("the interface is a node and nodes are sampled");
            self.node_tangent_angle(i) - phi
        });
        let h0 = self.reference_height();
        Observables {
            dbeta_out: self.edge_tangent_angle() - last.phi,
            dbeta_in,
            apex_deflection: h0 - (first.z - last.z),
        }
    }

    /// Checks that the meridian of state `u` keeps its orientation where a node carries
    /// its stretch as an unknown: the interface's two stretches lambda-, lambda+ (each
    /// side's (r', z') = lambda (cos phi, -sin phi)) and a clamped edge's lambda must stay
    /// positive. The membrane strain (lambda^2 - 1)/2 cannot tell lambda from -lambda, so
    /// the discrete energy has equilibria through lambda = 0 (the meridian squeezed to a
    /// point and turned back on itself, the same curve as (phi + pi, -lambda)) that no
    /// material reaches; a path that finds them goes round spurious loops of folds.
    /// Returns a description of the first violation. (An ordinary node's (r', z') would
    /// have to pass through the origin of its plane to turn back, which a path does not
    /// do generically.)
    pub fn folded_over(&self, u: &[f64]) -> Option<String> {
        use crate::model::NodeDofs;
        self.node_dofs
            .iter()
            .enumerate()
            .find_map(|(i, nd)| {
                let stretches: Vec<(&str, usize)> = match *nd {
                    NodeDofs::Interface {
                        lam_minus,
                        lam_plus,
                        ..
                    } => vec![("lambda-", lam_minus), ("lambda+", lam_plus)],
                    NodeDofs::EdgeClamped { lam } => vec![("lambda", lam)],
                    _ => Vec::new(),
                };
                stretches
                    .into_iter()
                    .find(|&(_, k)| u[k] <= 0.0)
                    .map(|(name, k)| {
                        format!(
                            "the meridian folds over at S = {:.4} mm: its stretch {name} = {:.4e} is not positive (the material there would be squeezed to a point and turned inside out)",
                            self.nodes_s[i], u[k]
                        )
                    })
            })
    }

    /// Checks that the revolved surface of state `u` does not pass through itself: the
    /// meridian stays off the axis (r > 0 away from the pole) and does not cross itself.
    /// Returns a description of the first violation.
    pub fn self_contact(&self, u: &[f64]) -> Option<String> {
        let m = self.meridian(u, 2);
        let tol = 1e-9 * self.params.radius;
        if let Some(p) = m.iter().skip(1).find(|p| p.r <= tol) {
            return Some(format!(
                "the meridian reaches the axis at S = {:.4} mm",
                p.s
            ));
        }
        let n = m.len();
        for i in 0..n - 1 {
            let (a0, a1) = ((m[i].r, m[i].z), (m[i + 1].r, m[i + 1].z));
            for j in i + 2..n - 1 {
                let (b0, b1) = ((m[j].r, m[j].z), (m[j + 1].r, m[j + 1].z));
                if segments_cross(a0, a1, b0, b1) {
                    return Some(format!(
                        "the meridian crosses itself between S = {:.4} and S = {:.4} mm",
                        m[i].s, m[j].s
                    ));
                }
            }
        }
        None
    }
}

/// The representative of `raw` (mod 2 pi) closest to `reference`.
fn unwrap(raw: f64, reference: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    raw + tau * ((reference - raw) / tau).round()
}

fn segments_cross(a0: (f64, f64), a1: (f64, f64), b0: (f64, f64), b1: (f64, f64)) -> bool {
    let orient = |p: (f64, f64), q: (f64, f64), r: (f64, f64)| {
        (q.0 - p.0) * (r.1 - p.1) - (q.1 - p.1) * (r.0 - p.0)
    };
    let d1 = orient(b0, b1, a0);
    let d2 = orient(b0, b1, a1);
    let d3 = orient(a0, a1, b0);
    let d4 = orient(a0, a1, b1);
    d1 * d2 < 0.0 && d3 * d4 < 0.0
}

/// Fields at one sampled meridian point, for output (docs/MODEL.md names and units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FieldSample {
    pub point: MeridianPoint,
    /// Rotation phi - Phi0 from the reference tangent angle (rad; phi - psi on the sphere).
    pub rotation: f64,
    /// Local stimulus kappa (1/mm).
    pub kappa: f64,
    /// Membrane strains g_s, g_t and bending strains p_s, p_t (1/mm).
    pub strains: [f64; 4],
    /// Stress resultants N_s, N_t (N/mm) and moments M_s, M_t (N mm/mm).
    pub resultants: [f64; 4],
}

impl ShellModel {
    /// Fields at `per_element` + 1 points per element (the pole itself is sampled just off
    /// the axis, where the hoop strain's 0/0 is resolved).
    pub fn field_samples(&self, u: &[f64], kappa: f64, per_element: usize) -> Vec<FieldSample> {
        let per = per_element.max(1);
        let mut out = Vec::new();
        let merid = self.meridian(u, per);
        let rad = self.params.radius;
        let mut k_idx = 0;
        for e in 0..self.n_elements() {
            let a = self.element_dofs(e, u);
            let le = self.element_length(e);
            let s_a = self.nodes_s[e];
            let aref: Vec<f64> = self.reference_dofs(e).iter().copied().collect();
            let active = self.element_active(e);
            let start = if e == 0 { 0 } else { 1 };
            for k in start..=per {
                let xi = if e == 0 && k == 0 {
                    1e-6
                } else {
                    k as f64 / per as f64
                };
                let b = crate::hermite::hermite_basis(xi, le);
                let q = |v: &[f64], d: &[f64; 4], off: usize| {
                    d[0] * v[off] + d[1] * v[off + 1] + d[2] * v[off + 4] + d[3] * v[off + 5]
                };
                let av: Vec<f64> = a.iter().copied().collect();
                let qd = [
                    q(&av, &b.n, 0),
                    q(&av, &b.d1, 0),
                    q(&av, &b.d2, 0),
                    q(&av, &b.d1, 2),
                    q(&av, &b.d2, 2),
                ];
                let qr = [
                    q(&aref, &b.n, 0),
                    q(&aref, &b.d1, 0),
                    q(&aref, &b.d2, 0),
                    q(&aref, &b.d1, 2),
                    q(&aref, &b.d2, 2),
                ];
                let refp = crate::strains::RefPoint::from_reference(qr);
                let st = crate::strains::strains(&qd, &refp);
                let psi = (s_a + xi * le) / rad;
                let kl = if active {
                    kappa * self.params.profile_factor(psi)
                } else {
                    0.0
                };
                let sec = self.params.section_at(active, psi);
                let point = merid[k_idx];
                k_idx += 1;
                // The reference tangent angle (psi on the sphere), from the same interpolant.
                let phi0 = (-qr[3]).atan2(qr[1]);
                out.push(FieldSample {
                    point,
                    rotation: point.phi - phi0,
                    kappa: kl,
                    strains: st,
                    resultants: sec.stresses_1d(&st, kl),
                });
            }
        }
        out
    }
}
