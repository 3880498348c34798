//! The third and fourth variations of the two-dimensional Koiter energy at an
//! axisymmetric state in a bifurcation mode of harmonic n: what Koiter's post-buckling
//! coefficient b needs (docs/MODEL.md §5b).
//!
//! With the mode dx = a(S) cos(nt) e_r + b(S) sin(nt) e_t + c(S) cos(nt) e_z, its
//! rotating-frame derivative vectors are dg = X_c cos(nt) + X_s sin(nt) (the T_c(n), T_s(n)
//! of [`crate::fourier`]). The derivatives of the density at the axisymmetric state do not
//! depend on t, so the azimuthal integrals are exact trigonometric moments:
//!
//! ```text
//! Int D4w[dg^4] dt = 3 pi/4 (Q[X_c^4] + Q[X_s^4]) + 6 pi/4 Q[X_c^2 X_s^2]
//! Int D3w[dg, dg, Y] dt = pi (T_cc + T_ss) . Y                    (Y of harmonic 0)
//!                       = pi/2 (T_cc - T_ss) . Y_c + pi T_cs . Y_s (Y of harmonic 2n)
//! ```
//!
//! with Q = D4w, T_xy = D3w[X_x, X_y, .]; only harmonics 0 and 2n receive the cubic term,
//! so the second-order field lives in them. The directional derivatives come from the
//! density itself on [`Taylor`] and [`Dual`] numbers, so they are exact to round-off. The
//! follower pressure's volume (cubic in the displacement) and the edge moment's angle
//! (atan2, through the complex logarithm) add their own terms; a dead pressure and the apex
//! force are linear and add none.

use crate::density2d::{density_2d, volume_density};
use crate::fourier::{G_COS, G_SIN, NF, NL, Term, V_COS, V_SIN, basis_of};
use crate::hermite::hermite_basis;
use crate::jet::Real;
use crate::model::{Loads, ShellModel};
use crate::params::PressureKind;
use crate::strains::{RefPoint, Section};
use crate::taylor::{Dual, Taylor};
use std::f64::consts::PI;

/// How the path's state moves with its parameter lambda at the bifurcation: du/dlambda
/// and the rates of the stimulus and of the loads (per unit of lambda).
#[derive(Clone, Debug)]
pub struct PathRate<'a> {
    pub du: &'a [f64],
    pub dkappa: f64,
    pub dloads: Loads,
}

/// The energy's variations in the mode phi (units: N mm per the mode's amplitude to the
/// power of the order).
#[derive(Clone, Debug)]
pub struct ModeExpansion {
    /// The harmonic of the mode.
    pub n: usize,
    /// D3 Pi[phi, phi, psi] for psi each local dof of harmonic 0 (index 0) and of
    /// harmonic 2n (index 1), per element: the right-hand sides of the second-order field.
    pub cubic: [Vec<[f64; NL]>; 2],
    /// D4 Pi[phi^4].
    pub quartic: f64,
    /// D2 Pi[phi, phi] = phi^T K_n phi (zero at the bifurcation: a check).
    pub stiffness: f64,
    /// d(phi^T K_n phi)/dlambda along the path ([`PathRate`]).
    pub stiffness_rate: f64,
}

/// A density over D components, written once over [`Real`].
trait Density<const D: usize> {
    fn eval<T: Real>(&self, g: &[T; D]) -> T;
}

struct Koiter<'a> {
    p: &'a RefPoint,
    kappa: f64,
    sec: &'a Section,
}

impl Density<15> for Koiter<'_> {
    fn eval<T: Real>(&self, g: &[T; 15]) -> T {
        density_2d(g, self.p, self.kappa, self.sec)
    }
}

struct Volume;

impl Density<8> for Volume {
    fn eval<T: Real>(&self, g: &[T; 8]) -> T {
        volume_density(g[0], g[1], [g[2], g[3], g[4]], [g[5], g[6], g[7]])
    }
}

/// D2 w(g0)[x, x].
fn second<const D: usize>(w: &impl Density<D>, g0: &[f64; D], x: &[f64; D]) -> f64 {
    let g: [Taylor<f64, 3>; D] = std::array::from_fn(|i| Taylor::line(g0[i], x[i]));
    2.0 * w.eval(&g).c[2]
}

/// D4 w(g0)[x^4].
fn quartic<const D: usize>(w: &impl Density<D>, g0: &[f64; D], x: &[f64; D]) -> f64 {
    let g: [Taylor<f64, 5>; D] = std::array::from_fn(|i| Taylor::line(g0[i], x[i]));
    24.0 * w.eval(&g).c[4]
}

/// (D2 w(g0)[x, x], D3 w(g0)[x, x, .]).
fn cubic<const D: usize>(w: &impl Density<D>, g0: &[f64; D], x: &[f64; D]) -> (f64, [f64; D]) {
    let g: [Taylor<Dual<D>, 3>; D] =
        std::array::from_fn(|i| Taylor::line(Dual::variable(g0[i], i), x[i]));
    let c2 = w.eval(&g).c[2];
    (2.0 * c2.v, c2.g.map(|t| 2.0 * t))
}

/// x = T(n) phi for the terms of T (a cos or sin part of dg, or of the volume's arguments).
fn apply<const D: usize>(terms: &[Term], n: f64, phi: &[f64; NF]) -> [f64; D] {
    let mut x = [0.0; D];
    for t in terms {
        x[t.row] += t.coeff * n.powi(t.power as i32) * phi[t.col];
    }
    x
}

/// fv += T(n)^T v: a covector on dg's components as one on the field values.
fn apply_transpose(terms: &[Term], n: f64, v: &[f64], fv: &mut [f64; NF]) {
    for t in terms {
        fv[t.col] += t.coeff * n.powi(t.power as i32) * v[t.row];
    }
}

/// The local dof of variable v (a, b, c) and Hermite function f (as in [`crate::fourier`]).
fn local(v: usize, f: usize) -> usize {
    6 * (f / 2) + 2 * v + f % 2
}

/// The field values (a, a', a'', b, ..., c'') at a point of the local dofs `dofs`.
fn field_values(basis: &[[f64; 4]; 3], dofs: &[f64]) -> [f64; NF] {
    std::array::from_fn(|i| {
        let (v, d) = (i / 3, i % 3);
        (0..4).map(|f| basis[d][f] * dofs[local(v, f)]).sum()
    })
}

/// out += weight B^T fv (a covector on the field values as one on the local dofs).
fn add_local(basis: &[[f64; 4]; 3], fv: &[f64; NF], weight: f64, out: &mut [f64; NL]) {
    for v in 0..3 {
        for f in 0..4 {
            out[local(v, f)] += weight * (0..3).map(|d| basis[d][f] * fv[3 * v + d]).sum::<f64>();
        }
    }
}

fn add<const D: usize>(a: &[f64; D], b: &[f64; D], s: f64) -> [f64; D] {
    std::array::from_fn(|i| a[i] + s * b[i])
}

fn dot<const D: usize>(a: &[f64; D], b: &[f64; D]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// One point's share of the expansion for a density w about g0 (rate dg0 of the state),
/// the mode's parts x_c, x_s, with quadrature weight `weight` (the azimuth's moments
/// included here) and the density's derivative along lambda at fixed g, `d2_rate(x)`
/// = d(D2 w[x, x])/dlambda (the stimulus's or the load's rate).
#[allow(clippy::too_many_arguments)]
fn point_terms<const D: usize>(
    w: &impl Density<D>,
    g0: &[f64; D],
    dg0: &[f64; D],
    xc: &[f64; D],
    xs: &[f64; D],
    weight: f64,
    d2_rate: &dyn Fn(&[f64; D]) -> f64,
    cos: &[Term],
    sin: &[Term],
    n: usize,
    basis: &[[f64; 4]; 3],
    out: &mut ModeExpansion,
    e: usize,
) {
    let (qc, qs) = (quartic(w, g0, xc), quartic(w, g0, xs));
    let qp = quartic(w, g0, &add(xc, xs, 1.0));
    let qm = quartic(w, g0, &add(xc, xs, -1.0));
    let mixed = (qp + qm - 2.0 * qc - 2.0 * qs) / 12.0;
    out.quartic += weight * (0.75 * PI * (qc + qs) + 1.5 * PI * mixed);

    let (d2c, tcc) = cubic(w, g0, xc);
    let (d2s, tss) = cubic(w, g0, xs);
    let (_, tpp) = cubic(w, g0, &add(xc, xs, 1.0));
    let tcs: [f64; D] = std::array::from_fn(|i| 0.5 * (tpp[i] - tcc[i] - tss[i]));
    out.stiffness += weight * PI * (d2c + d2s);
    out.stiffness_rate +=
        weight * PI * (dot(&add(&tcc, &tss, 1.0), dg0) + d2_rate(xc) + d2_rate(xs));

    // Harmonic 0: Y = T_c(0) psi.
    let v0: [f64; D] = std::array::from_fn(|i| PI * (tcc[i] + tss[i]));
    let mut fv = [0.0; NF];
    apply_transpose(cos, 0.0, &v0, &mut fv);
    add_local(basis, &fv, weight, &mut out.cubic[0][e]);
    // Harmonic 2n: Y = T_c(2n) psi cos(2nt) + T_s(2n) psi sin(2nt).
    let m = 2.0 * n as f64;
    let vc: [f64; D] = std::array::from_fn(|i| 0.5 * PI * (tcc[i] - tss[i]));
    let vs: [f64; D] = std::array::from_fn(|i| PI * tcs[i]);
    let mut fv = [0.0; NF];
    apply_transpose(cos, m, &vc, &mut fv);
    apply_transpose(sin, m, &vs, &mut fv);
    add_local(basis, &fv, weight, &mut out.cubic[1][e]);
}

/// The axisymmetric state's derivative vectors g at a Gauss point from q = (r, r_xi,
/// r_xixi, z_xi, z_xixi): g_t = r e_t, g_xit = r_xi e_t, g_tt = -r e_r.
fn axisymmetric_g(q: [f64; 5]) -> [f64; 15] {
    let [r, rx, rxx, zx, zxx] = q;
    [
        rx, 0.0, zx, 0.0, r, 0.0, rxx, 0.0, zxx, 0.0, rx, 0.0, -r, 0.0, 0.0,
    ]
}

/// The volume density's arguments (y1, y2, g_xi, g_t) at the axisymmetric state.
fn axisymmetric_v(r: f64, rx: f64, zx: f64) -> [f64; 8] {
    [r, 0.0, rx, 0.0, zx, 0.0, r, 0.0]
}

/// Complex numbers as (re, im), for the edge angle arg(r_S - i z_S).
fn cmul(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0)
}

fn cdiv(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    let d = b.0 * b.0 + b.1 * b.1;
    ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
}

impl ShellModel {
    /// Why the post-buckling expansion cannot be formed for this model, if it cannot: at
    /// a split-stretch interface the perturbation's images depend on the state and the
    /// interface's constraint is curved, and its third and fourth variations are not
    /// derived.
    pub fn expansion_refusal(&self) -> Option<String> {
        (self.interface_node.is_some() && !self.params.continuous_stretch).then(|| {
            "the split-stretch interface between the active and passive regions: its \
             constraint's third and fourth variations are not derived (a cap without an \
             interface, or shell.continuous_stretch = true, gives b)"
                .to_string()
        })
    }

    /// The third and fourth variations of the 2D energy at the axisymmetric state `u`
    /// under `kappa` and `loads`, in the mode `mode` of harmonic `n` (local element values
    /// (a, a', b, b', c, c') at both ends per element, as
    /// [`crate::fourier::Harmonic::local_values`]), and the rate of phi^T K_n phi along the
    /// path `rate` (module documentation). Err: [`ShellModel::expansion_refusal`].
    pub fn mode_expansion(
        &self,
        u: &[f64],
        kappa: f64,
        loads: &Loads,
        n: usize,
        mode: &[Vec<f64>],
        rate: &PathRate,
    ) -> Result<ModeExpansion, String> {
        if let Some(why) = self.expansion_refusal() {
            return Err(why);
        }
        assert!(n >= 1, "a mode of harmonic n >= 1");
        let ne = self.n_elements();
        let mut out = ModeExpansion {
            n,
            cubic: [vec![[0.0; NL]; ne], vec![[0.0; NL]; ne]],
            quartic: 0.0,
            stiffness: 0.0,
            stiffness_rate: 0.0,
        };
        let nf = n as f64;
        let follower = loads.pressure_kind == PressureKind::Follower;
        let (pressure, dpressure) = if follower {
            (loads.pressure, rate.dloads.pressure)
        } else {
            (0.0, 0.0)
        };
        for e in 0..ne {
            let el = &self.elements[e].data;
            let a = self.element_dofs(e, u);
            // The element dofs are affine in u (no interface): their rate is the
            // difference of two images.
            let plus: Vec<f64> = u.iter().zip(rate.du).map(|(x, d)| x + d).collect();
            let da = self.element_dofs(e, &plus) - a;
            let dofs = &mode[e];
            for gp in &el.points {
                let basis = basis_of(&gp.b);
                let phi = field_values(&basis, dofs);
                let g0 = axisymmetric_g((gp.b * a).into());
                let dg0 = axisymmetric_g((gp.b * da).into());
                let (xc, xs) = (apply(&G_COS, nf, &phi), apply(&G_SIN, nf, &phi));
                let kappa_gp = kappa * gp.kappa_factor;
                let w = Koiter {
                    p: &gp.reference,
                    kappa: kappa_gp,
                    sec: &el.section,
                };
                let dk = rate.dkappa * gp.kappa_factor;
                // D2 w is affine in kappa: its rate is a difference (exact to round-off).
                let w1 = Koiter {
                    kappa: kappa_gp + dk,
                    ..w
                };
                let d2_rate = |x: &[f64; 15]| {
                    if dk == 0.0 {
                        0.0
                    } else {
                        second(&w1, &g0, x) - second(&w, &g0, x)
                    }
                };
                // gp.weight carries 2 pi r0 J0; the azimuth's moments come in point_terms.
                let weight = gp.weight / (2.0 * PI);
                point_terms(
                    &w, &g0, &dg0, &xc, &xs, weight, &d2_rate, &G_COS, &G_SIN, n, &basis, &mut out,
                    e,
                );
            }
            if pressure != 0.0 || dpressure != 0.0 {
                // The 5-point rule integrates the volume exactly, as in the tangents.
                for (xi, wq) in crate::hermite::gauss_legendre(5) {
                    let b = hermite_basis(xi, el.le);
                    let basis = [b.n, b.d1, b.d2];
                    let field = |x: &crate::element::Vec8, d: usize, off: usize| {
                        (0..4)
                            .map(|f| basis[d][f] * x[4 * (f / 2) + off + f % 2])
                            .sum::<f64>()
                    };
                    let v0 = axisymmetric_v(field(&a, 0, 0), field(&a, 1, 0), field(&a, 1, 2));
                    let dv0 = axisymmetric_v(field(&da, 0, 0), field(&da, 1, 0), field(&da, 1, 2));
                    let phi = field_values(&basis, dofs);
                    let (xc, xs) = (apply(&V_COS, nf, &phi), apply(&V_SIN, nf, &phi));
                    // The load's rate at fixed geometry: dp D2V[x, x].
                    let d2_rate = |x: &[f64; 8]| dpressure * second(&Volume, &v0, x);
                    let scaled = ScaledVolume(pressure);
                    point_terms(
                        &scaled, &v0, &dv0, &xc, &xs, wq, &d2_rate, &V_COS, &V_SIN, n, &basis,
                        &mut out, e,
                    );
                }
            }
        }
        if loads.edge_moment != 0.0 || rate.dloads.edge_moment != 0.0 {
            self.add_edge_moment_terms(u, loads, rate, mode, &mut out);
        }
        Ok(out)
    }

    /// The edge moment's potential (coef / 2 pi) Int arg(z(t)) dt, z = r_S - i z_S at the
    /// edge and coef = 2 pi r0 M ([`crate::fourier`]): D^k arg[dz_1..dz_k] =
    /// Im[(-1)^(k-1) (k-1)! prod dz_i / z^k], with the mode's dz = (a' - i c') cos(nt).
    fn add_edge_moment_terms(
        &self,
        u: &[f64],
        loads: &Loads,
        rate: &PathRate,
        mode: &[Vec<f64>],
        out: &mut ModeExpansion,
    ) {
        let e = self.n_elements() - 1;
        let a = self.element_dofs(e, u);
        let plus: Vec<f64> = u.iter().zip(rate.du).map(|(x, d)| x + d).collect();
        let da = self.element_dofs(e, &plus) - a;
        let r0 = self.params.radius * self.params.theta.sin();
        let c = r0 * loads.edge_moment;
        let dc = r0 * rate.dloads.edge_moment;
        let z = (a[5], -a[7]);
        let dz_state = (da[5], -da[7]);
        // Local dofs of the edge end: a' = 7, c' = 11.
        let q = cdiv((mode[e][7], -mode[e][11]), z);
        let q2 = cmul(q, q);
        let im = |x: (f64, f64)| x.1;
        out.quartic += c * 0.75 * PI * im(cmul(q2, q2)) * -6.0;
        out.stiffness += c * PI * -im(q2);
        out.stiffness_rate += c * PI * 2.0 * im(cmul(q2, cdiv(dz_state, z))) + dc * PI * -im(q2);
        for (k, share) in [(0, PI), (1, 0.5 * PI)] {
            for (dof, dzpsi) in [(7, (1.0, 0.0)), (11, (0.0, -1.0))] {
                out.cubic[k][e][dof] += c * share * 2.0 * im(cmul(q2, cdiv(dzpsi, z)));
            }
        }
    }

    /// The largest normal displacement of a mode (local element values) about the
    /// axisymmetric state `u`, over the nodes: |a n_r + c n_z| with n the normal of the
    /// deformed meridian (mm per unit amplitude).
    pub fn mode_normal_amplitude(&self, u: &[f64], mode: &[Vec<f64>]) -> f64 {
        let mut m: f64 = 0.0;
        for (e, dofs) in mode.iter().enumerate() {
            let a = self.element_dofs(e, u);
            for end in 0..2 {
                let (rs, zs) = (a[4 * end + 1], a[4 * end + 3]);
                let len = rs.hypot(zs);
                let (ma, mc) = (dofs[6 * end], dofs[6 * end + 4]);
                m = m.max(((-zs * ma + rs * mc) / len).abs());
            }
        }
        m
    }
}

/// The follower pressure's potential density p v.
struct ScaledVolume(f64);

impl Density<8> for ScaledVolume {
    fn eval<T: Real>(&self, g: &[T; 8]) -> T {
        Volume.eval(g) * self.0
    }
}
