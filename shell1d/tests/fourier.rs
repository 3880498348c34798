//! GOAL: the harmonic operators K_n are the second variation of the 2D Koiter energy:
//! K_0 equals the axisymmetric tangent; K_1 annihilates the lateral translation at any
//! state and the tilt at an equilibrium; each K_n matches central differences of the 2D
//! energy evaluated directly on the perturbed surface with an azimuthal trapezoid rule
//! (independent of the exact azimuthal integration).

// Index loops mirror the formulas.
#![allow(clippy::needless_range_loop)]

mod common;

use common::{dense, dense_tangent, equilibrium};
use shell1d::fourier::density_2d;
use shell1d::hermite::{gauss_legendre, hermite_basis};
use shell1d::strains::{RefPoint, Section};
use shell1d::{ShellModel, ShellParams};

fn model() -> ShellModel {
    let mut p = ShellParams::reference_cap();
    p.elements = 10;
    ShellModel::new(p).unwrap()
}

fn deformed(m: &ShellModel) -> Vec<f64> {
    let mut u = m.reference_state();
    let sc = m.unknown_scales().to_vec();
    // Positions (their scale is a length, above 1 mm) move by 1 % of the radius, angles and
    // stretches by 0.03: a state independent of the arclength's choice of scales.
    let radius = m.params.radius;
    for (i, v) in u.iter_mut().enumerate() {
        let amp = if sc[i] > 1.0 { 0.01 * radius } else { 0.03 };
        *v += amp * (0.37 * i as f64).sin();
    }
    u
}

/// max_ij |a_ij - b_ij|.
fn max_diff(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| x.iter().zip(y).map(|(p, q)| (p - q).abs()))
        .fold(0.0, f64::max)
}

#[test]
fn k0_is_the_dense_tangent() {
    let m = model();
    let u = deformed(&m);
    let kappa = 0.05;
    let h = m.harmonic(0);
    assert_eq!(
        h.ndof,
        m.ndof(),
        "same unknowns (a, a', c, c') = (r, r', z, z')"
    );
    let k0 = dense(h.ndof, &h.pattern, &m.harmonic_tangent(&h, &u, kappa));
    let kt = dense_tangent(&m, &u, kappa);
    let scale = kt.iter().flatten().map(|v| v.abs()).fold(0.0, f64::max);
    let worst = max_diff(&k0, &kt);
    println!("K_0 vs axisymmetric tangent: {worst:e} of {scale:e}");
    assert!(worst < 1e-11 * scale);
}

#[test]
fn k0_is_the_axisymmetric_tangent_across_a_split_stretch_interface() {
    // Edge and bulk caps at an equilibrium: the interface's (r, z, phi, lambda-, lambda+)
    // are K_0's (a, c, omega, t-, t+), and the constraint-curvature term of K_n is, for
    // n = 0 and at equilibrium, the axisymmetric tangent's own second derivative of
    // (r', z') = lambda (cos phi, -sin phi): they agree entry by entry.
    for config in [shell1d::Config::Edge, shell1d::Config::Bulk] {
        let mut p = ShellParams::reference_cap().with_active(config, 0.5);
        p.elements = 10;
        p.e_active = 1.7;
        let m = ShellModel::new(p).unwrap();
        assert!(m.interface_node.is_some());
        let kappa = 0.06;
        let u = equilibrium(&m, kappa);
        let h = m.harmonic(0);
        assert_eq!(h.ndof, m.ndof());
        let k0 = dense(h.ndof, &h.pattern, &m.harmonic_tangent(&h, &u, kappa));
        let kt = dense_tangent(&m, &u, kappa);
        let scale = kt.iter().flatten().map(|v| v.abs()).fold(0.0, f64::max);
        let worst = max_diff(&k0, &kt);
        // The same at a state off equilibrium differs by the forces along the tangent:
        // the term is the constraint's, not a copy of the axisymmetric one.
        let off = deformed(&m);
        let k0_off = dense(h.ndof, &h.pattern, &m.harmonic_tangent(&h, &off, kappa));
        let kt_off = dense_tangent(&m, &off, kappa);
        let off_diff = max_diff(&k0_off, &kt_off);
        println!(
            "{config:?}: K_0 vs axisymmetric tangent at equilibrium {worst:e} of {scale:e} \
             (off equilibrium {off_diff:e})"
        );
        assert!(worst < 1e-10 * scale, "{worst:e}");
        assert!(off_diff > 1e3 * worst);
    }
}

#[test]
fn k1_translation_is_a_null_mode() {
    let m = model();
    let u = deformed(&m);
    let h = m.harmonic(1);
    let k1 = dense(h.ndof, &h.pattern, &m.harmonic_tangent(&h, &u, 0.05));
    // Lateral translation e_x = e_r cos t - e_t sin t: a = 1, b = -1, derivatives 0. The
    // unknowns per node are (a, a', b, b', c, c') except at the pole (a, a', b', c').
    let mut v = vec![0.0; h.ndof];
    v[0] = 1.0; // pole a (b = -a there)
    let per = 6;
    for node in 1..m.nodes_s.len() {
        let base = 4 + (node - 1) * per;
        v[base] = 1.0;
        v[base + 2] = -1.0;
    }
    let kv: Vec<f64> = (0..h.ndof)
        .map(|i| (0..h.ndof).map(|j| k1[i][j] * v[j]).sum())
        .collect();
    let scale = k1.iter().flatten().map(|v| v.abs()).fold(0.0, f64::max);
    let worst = kv.iter().map(|x| x.abs()).fold(0.0, f64::max);
    println!("K_1 translation: |K v| = {worst:e} (scale {scale:e})");
    assert!(worst < 1e-10 * scale);
}

/// A harmonic perturbation: its n, local element values (12 per element) and the
/// interface's second-order correction (see [`interface_correction`]).
struct Perturbation<'a> {
    n: usize,
    local: &'a [Vec<f64>],
    corr: Option<(usize, [f64; 2])>,
}

/// E(eps) = Int Int w(g0 + eps dg(t)) r0 J0 dxi dt by Gauss in xi and an M-point trapezoid
/// in t, for the perturbation `pert`.
fn energy_2d(
    m: &ShellModel,
    u: &[f64],
    kappa: f64,
    pert: &Perturbation,
    eps: f64,
    mpts: usize,
) -> f64 {
    let (n, v, corr) = (pert.n, pert.local, pert.corr);
    let mut total = 0.0;
    for e in 0..m.n_elements() {
        let kappa = if m.element_active(e) { kappa } else { 0.0 };
        let sec = *m.point_section(e, 0);
        let a = m.element_dofs(e, u);
        let le = m.element_length(e);
        let s_a = m.nodes_s[e];
        let (pa, pb) = (s_a / m.params.radius, (s_a + le) / m.params.radius);
        let rad = m.params.radius;
        let ar = [
            rad * pa.sin(),
            pa.cos(),
            rad * pa.cos(),
            -pa.sin(),
            rad * pb.sin(),
            pb.cos(),
            rad * pb.cos(),
            -pb.sin(),
        ];
        for (xi, w) in gauss_legendre(4) {
            let b = hermite_basis(xi, le);
            let q = |x: &[f64], d: &[f64; 4], off: usize| {
                d[0] * x[off] + d[1] * x[off + 1] + d[2] * x[off + 4] + d[3] * x[off + 5]
            };
            let av: Vec<f64> = a.iter().copied().collect();
            let (r, rx, rxx, zx, zxx) = (
                q(&av, &b.n, 0),
                q(&av, &b.d1, 0),
                q(&av, &b.d2, 0),
                q(&av, &b.d1, 2),
                q(&av, &b.d2, 2),
            );
            let refp = RefPoint::from_reference([
                q(&ar, &b.n, 0),
                q(&ar, &b.d1, 0),
                q(&ar, &b.d2, 0),
                q(&ar, &b.d1, 2),
                q(&ar, &b.d2, 2),
            ]);
            // A second-order, axisymmetric correction of one element's end derivative
            // (r', z') (its B end: Hermite function 3).
            let (r, rx, rxx, zx, zxx) = match corr {
                Some((ec, [cr, cz])) if ec == e => {
                    let e2 = eps * eps;
                    (
                        r + e2 * cr * b.n[3],
                        rx + e2 * cr * b.d1[3],
                        rxx + e2 * cr * b.d2[3],
                        zx + e2 * cz * b.d1[3],
                        zxx + e2 * cz * b.d2[3],
                    )
                }
                _ => (r, rx, rxx, zx, zxx),
            };
            // Perturbation fields and xi-derivatives at this point.
            let f = |field: usize, d: &[f64; 4]| -> f64 {
                let ve = &v[e];
                d[0] * ve[2 * field]
                    + d[1] * ve[2 * field + 1]
                    + d[2] * ve[6 + 2 * field]
                    + d[3] * ve[6 + 2 * field + 1]
            };
            let (fa, fb, fc) = (f(0, &b.n), f(1, &b.n), f(2, &b.n));
            let (fax, fbx, fcx) = (f(0, &b.d1), f(1, &b.d1), f(2, &b.d1));
            let (faxx, fbxx, fcxx) = (f(0, &b.d2), f(1, &b.d2), f(2, &b.d2));
            for k in 0..mpts {
                let t = std::f64::consts::TAU * k as f64 / mpts as f64;
                let nf = n as f64;
                let (c, s) = ((nf * t).cos(), (nf * t).sin());
                // The perturbed surface in the rotating frame, from scratch:
                // y = (r + eps a C, eps b S, z + eps c C); g_t = y_t + J y, etc.
                let y = [r + eps * fa * c, eps * fb * s, 0.0];
                let yx = [rx + eps * fax * c, eps * fbx * s, zx + eps * fcx * c];
                let yxx = [rxx + eps * faxx * c, eps * fbxx * s, zxx + eps * fcxx * c];
                let yt = [-eps * nf * fa * s, eps * nf * fb * c, -eps * nf * fc * s];
                let yxt = [-eps * nf * fax * s, eps * nf * fbx * c, -eps * nf * fcx * s];
                let ytt = [
                    -eps * nf * nf * fa * c,
                    -eps * nf * nf * fb * s,
                    -eps * nf * nf * fc * c,
                ];
                let jv = |x: [f64; 3]| [-x[1], x[0], 0.0];
                let gt = [yt[0] + jv(y)[0], yt[1] + jv(y)[1], yt[2]];
                let gxt = [yxt[0] + jv(yx)[0], yxt[1] + jv(yx)[1], yxt[2]];
                let jjy = jv(jv(y));
                let jyt = jv(yt);
                let gtt = [
                    ytt[0] + 2.0 * jyt[0] + jjy[0],
                    ytt[1] + 2.0 * jyt[1] + jjy[1],
                    ytt[2],
                ];
                let g = [
                    yx[0], yx[1], yx[2], gt[0], gt[1], gt[2], yxx[0], yxx[1], yxx[2], gxt[0],
                    gxt[1], gxt[2], gtt[0], gtt[1], gtt[2],
                ];
                total += density_2d(&g, &refp, kappa, &sec)
                    * refp.r0
                    * refp.j0
                    * w
                    * std::f64::consts::TAU
                    / mpts as f64;
            }
        }
    }
    total
}

/// The perturbed surface must keep the interface's tangents coplanar with g_t,
/// c = (g_xi- x g_xi+) . g_t = 0, to second order: a correction eps^2 w nu of the minus
/// element's end derivative with (g_xi+ x g_t) . nu w = -T, T the quadratic part of c
/// (from cross products, directly). Only w's azimuthal mean meets the t-independent
/// first variation of an axisymmetric state, so the correction is that mean. None without
/// a split-stretch interface.
fn interface_correction(
    m: &ShellModel,
    u: &[f64],
    n: usize,
    local: &[Vec<f64>],
    mpts: usize,
) -> Option<(usize, [f64; 2])> {
    let i = m.interface_node?;
    let shell1d::NodeDofs::Interface { phi, .. } = m.node_dofs[i] else {
        return None;
    };
    let (em, ep) = (i - 1, i);
    let am = m.element_dofs(em, u);
    let ap = m.element_dofs(ep, u);
    let gm = [am[5], 0.0, am[7]];
    let gp = [ap[1], 0.0, ap[3]];
    let gt = [0.0, am[4], 0.0];
    let (sp, cp) = u[phi].sin_cos();
    let nu = [-sp, 0.0, -cp];
    let cross = |x: [f64; 3], y: [f64; 3]| {
        [
            x[1] * y[2] - x[2] * y[1],
            x[2] * y[0] - x[0] * y[2],
            x[0] * y[1] - x[1] * y[0],
        ]
    };
    let dot = |x: [f64; 3], y: [f64; 3]| x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
    let (lm, lp) = (&local[em], &local[ep]);
    let (a, b, c) = (lm[6], lm[8], lm[10]);
    let nf = n as f64;
    let mut mean = 0.0;
    for k in 0..mpts {
        let t = std::f64::consts::TAU * k as f64 / mpts as f64;
        let (cn, sn) = ((nf * t).cos(), (nf * t).sin());
        let dm = [lm[7] * cn, lm[9] * sn, lm[11] * cn];
        let dp = [lp[1] * cn, lp[3] * sn, lp[5] * cn];
        let dt = [(-nf * a - b) * sn, (nf * b + a) * cn, -nf * c * sn];
        let quad = dot(cross(dm, dp), gt) + dot(cross(dm, gp), dt) + dot(cross(gm, dp), dt);
        mean += -quad / dot(cross(gp, gt), nu) / mpts as f64;
    }
    Some((em, [mean * nu[0], mean * nu[2]]))
}

#[test]
fn kn_matches_differences_of_the_2d_energy() {
    // The full cap, and an edge cap with a split-stretch interface (stretch and shear jump
    // there, the local a', c' mix the interface's t and omega with state factors) and
    // different moduli.
    let mut edge = ShellParams::reference_cap().with_active(shell1d::Config::Edge, 0.5);
    edge.elements = 10;
    edge.e_active = 1.7;
    let edge = ShellModel::new(edge).unwrap();
    assert!(edge.interface_node.is_some());
    for m in [model(), edge] {
        let u = deformed(&m);
        let kappa = 0.05;
        for n in [0usize, 1, 2, 3, 5] {
            let h = m.harmonic(n);
            let kn = dense(h.ndof, &h.pattern, &m.harmonic_tangent(&h, &u, kappa));
            // A perturbation in the harmonic's unknowns, mapped to local element dofs by
            // probing K_n's own dof map through the quadratic form: use unit-free smooth values.
            let x: Vec<f64> = (0..h.ndof).map(|i| (0.7 * i as f64).sin() * 0.01).collect();
            let quad: f64 = (0..h.ndof)
                .map(|i| (0..h.ndof).map(|j| x[i] * kn[i][j] * x[j]).sum::<f64>())
                .sum();
            let local = h.local_values(&x, &m.interface_factors(&u));
            // Fourth-order central difference: truncation O(eps^4), round-off O(1e-16 E / eps^2).
            let eps = 2e-3;
            let mpts = 4 * n + 9;
            let pert = Perturbation {
                n,
                local: &local,
                corr: interface_correction(&m, &u, n, &local, mpts),
            };
            let e = |k: f64| energy_2d(&m, &u, kappa, &pert, k * eps, mpts);
            let fd = (-e(2.0) + 16.0 * e(1.0) - 30.0 * e(0.0) + 16.0 * e(-1.0) - e(-2.0))
                / (12.0 * eps * eps);
            println!("n = {n}: x^T K_n x = {quad:.10e}, d2E/deps2 = {fd:.10e}");
            assert!(
                (fd - quad).abs() < 1e-5 * quad.abs(),
                "n = {n}: {fd:e} vs {quad:e}"
            );
        }
    }
}

#[test]
fn k0_with_follower_pressure_is_the_dense_tangent() {
    use shell1d::{PressureKind, Support};
    for support in [Support::Free, Support::Hinged, Support::Clamped] {
        let mut p = ShellParams::reference_cap();
        p.elements = 10;
        p.support = support;
        p.pressure = 0.01;
        p.pressure_kind = PressureKind::Follower;
        let m = ShellModel::new(p).unwrap();
        let u = deformed(&m);
        let h = m.harmonic(0);
        assert_eq!(h.ndof, m.ndof());
        let k0 = dense(h.ndof, &h.pattern, &m.harmonic_tangent(&h, &u, 0.03));
        let mut kt = dense_tangent(&m, &u, 0.03);
        // The clamped edge's one unknown is the stretch lambda in the axisymmetric model,
        // (r', z') = lambda (cos theta, -sin theta), and a' in the harmonic one (with
        // c' = -a' tan theta): lambda = a' / cos(theta), so K_0 = T^T K T with T scaling
        // that unknown's row and column by 1 / cos(theta).
        if support == Support::Clamped {
            let shell1d::NodeDofs::EdgeClamped { lam } = *m.node_dofs.last().unwrap() else {
                panic!("a clamped edge node")
            };
            let sc = 1.0 / m.params.theta.cos();
            for i in 0..m.ndof() {
                kt[i][lam] *= sc;
                kt[lam][i] *= sc;
            }
        }
        let scale = kt.iter().flatten().map(|v| v.abs()).fold(0.0, f64::max);
        let worst = max_diff(&k0, &kt);
        println!("{support:?}: K_0 with pressure vs axisymmetric tangent: {worst:e} of {scale:e}");
        assert!(worst < 1e-11 * scale);
    }
}

/// The enclosed volume of a perturbed surface by two divergence forms: F = (x, y, 0)/2
/// (the one K_n uses) and F = (0, 0, z), whose fluxes through the fixed base differ only by
/// a constant, so their second variations agree for a supported edge.
#[test]
fn the_volume_form_is_independent_of_its_field() {
    use shell1d::Support;
    use shell1d::fourier::volume_density;
    let mut p = ShellParams::reference_cap();
    p.elements = 10;
    p.support = Support::Hinged;
    let m = ShellModel::new(p).unwrap();
    let u = deformed(&m);
    for n in [0usize, 1, 2, 3] {
        let h = m.harmonic(n);
        let x: Vec<f64> = (0..h.ndof).map(|i| (0.7 * i as f64).sin() * 0.01).collect();
        let local = h.local_values(&x, &m.interface_factors(&u));
        let vol = |eps: f64, which: u8| -> f64 {
            let mut total = 0.0;
            let mpts = 4 * n + 9;
            for e in 0..m.n_elements() {
                let a = m.element_dofs(e, &u);
                let le = m.element_length(e);
                for (xi, w) in gauss_legendre(5) {
                    let b = hermite_basis(xi, le);
                    let q = |x: &[f64], d: &[f64; 4], off: usize| {
                        d[0] * x[off] + d[1] * x[off + 1] + d[2] * x[off + 4] + d[3] * x[off + 5]
                    };
                    let av: Vec<f64> = a.iter().copied().collect();
                    let (r, rx, z, zx) = (
                        q(&av, &b.n, 0),
                        q(&av, &b.d1, 0),
                        q(&av, &b.n, 2),
                        q(&av, &b.d1, 2),
                    );
                    let ve = &local[e];
                    let f = |field: usize, d: &[f64; 4]| {
                        d[0] * ve[2 * field]
                            + d[1] * ve[2 * field + 1]
                            + d[2] * ve[6 + 2 * field]
                            + d[3] * ve[6 + 2 * field + 1]
                    };
                    let (fa, fb, fc, fax, fbx, fcx) = (
                        f(0, &b.n),
                        f(1, &b.n),
                        f(2, &b.n),
                        f(0, &b.d1),
                        f(1, &b.d1),
                        f(2, &b.d1),
                    );
                    for k in 0..mpts {
                        let t = std::f64::consts::TAU * k as f64 / mpts as f64;
                        let nf = n as f64;
                        let (c, s) = ((nf * t).cos(), (nf * t).sin());
                        let y = [r + eps * fa * c, eps * fb * s, z + eps * fc * c];
                        let gx = [rx + eps * fax * c, eps * fbx * s, zx + eps * fcx * c];
                        let yt = [-eps * nf * fa * s, eps * nf * fb * c, -eps * nf * fc * s];
                        let gt = [yt[0] - y[1], yt[1] + y[0], yt[2]];
                        let dt = std::f64::consts::TAU / mpts as f64;
                        total += w
                            * dt
                            * if which == 0 {
                                volume_density(y[0], y[1], gx, gt)
                            } else {
                                y[2] * (gx[0] * gt[1] - gx[1] * gt[0])
                            };
                    }
                }
            }
            total
        };
        // V is a cubic polynomial in eps: the 5-point formula is exact for any step, so a
        // large one keeps round-off (V itself is 1e8 times larger) out.
        let eps = 0.5;
        let d2 = |which: u8| {
            (-vol(2.0 * eps, which) + 16.0 * vol(eps, which) - 30.0 * vol(0.0, which)
                + 16.0 * vol(-eps, which)
                - vol(-2.0 * eps, which))
                / (12.0 * eps * eps)
        };
        let (a, b) = (d2(0), d2(1));
        println!("n = {n}: d2V (F = (x, y, 0)/2) = {a:.10e}, (F = (0, 0, z)) = {b:.10e}");
        assert!((a - b).abs() < 1e-6 * a.abs().max(b.abs()));
    }
}

#[test]
fn the_closed_form_density_hessian_is_the_jet_hessian() {
    use shell1d::fourier::density_2d_hessian;
    use shell1d::jet::Jet;
    // A general, non-axisymmetric surface point (every component of g non-zero) with an
    // off-unit reference metric and both curvature terms.
    let g: [f64; 15] = std::array::from_fn(|i| {
        let base = [
            1.3, 0.2, -0.7, 0.15, 4.1, 0.3, 0.05, -0.02, 0.04, 0.01, 1.2, 0.03,
        ];
        base.get(i).copied().unwrap_or(-4.0 + 0.1 * i as f64) + 0.01 * (i as f64).cos()
    });
    let refp = RefPoint {
        r0: 4.0,
        j0: 1.4,
        bs0: 0.04,
        bt0: 0.035,
    };
    // A homogeneous section, and a layered one (coupling B, membrane eigenstrain).
    let layer = |z0: f64, z1: f64, e: f64, nu: f64, phi0: f64, phi1: f64| shell1d::strains::Layer {
        z0,
        z1,
        e,
        nu,
        phi0,
        phi1,
    };
    let layered = Section::layered(&[
        layer(-0.6, -0.1, 2.0, 0.3, 0.5, 0.0),
        layer(-0.1, 0.15, 0.7, 0.45, 0.0, -2.0),
        layer(0.15, 0.4, 1.3, 0.2, -1.0, 0.0),
    ]);
    for sec in [Section::new(3.0, 0.9, 0.3), layered] {
        let kappa = 0.11;
        let gj: [Jet<15>; 15] = std::array::from_fn(|i| Jet::<15>::variable(g[i], i));
        let jet = density_2d(&gj, &refp, kappa, &sec);
        let closed = density_2d_hessian(&g, &refp, kappa, &sec);
        let scale = jet.h.iter().flatten().map(|x| x.abs()).fold(0.0, f64::max);
        let worst = (0..15)
            .flat_map(|i| (0..15).map(move |j| (i, j)))
            .map(|(i, j)| (jet.h[i][j] - closed[i][j]).abs())
            .fold(0.0, f64::max);
        println!("closed-form vs jet Hessian: {worst:.2e} of {scale:.2e}");
        assert!(worst < 1e-13 * scale, "{worst:e}");
    }
}

#[test]
fn k0_with_an_edge_moment_is_the_dense_tangent() {
    use shell1d::Support;
    for support in [Support::Free, Support::Hinged] {
        let mut p = ShellParams::reference_cap();
        p.elements = 10;
        p.support = support;
        p.edge_moment = 0.7;
        let m = ShellModel::new(p).unwrap();
        let u = deformed(&m);
        let h = m.harmonic(0);
        let k0 = dense(h.ndof, &h.pattern, &m.harmonic_tangent(&h, &u, 0.03));
        let kt = dense_tangent(&m, &u, 0.03);
        // Without the moment's own stiffness the two differ at the edge's (r', z'):
        // the comparison sees it.
        let mut q = m.params.clone();
        q.edge_moment = 0.0;
        let m0 = ShellModel::new(q).unwrap();
        let k_bare = dense(h.ndof, &h.pattern, &m0.harmonic_tangent(&h, &u, 0.03));
        let scale = kt.iter().flatten().map(|v| v.abs()).fold(0.0, f64::max);
        let (worst, bare) = (max_diff(&k0, &kt), max_diff(&k_bare, &kt));
        println!(
            "{support:?}: K_0 with edge moment: {worst:e} (without its stiffness {bare:e}) of {scale:e}"
        );
        assert!(worst < 1e-11 * scale && bare > 1e3 * worst.max(1e-300));
    }
}

#[test]
fn the_edge_moment_stiffness_of_kn_matches_differences_of_its_potential() {
    // The potential Int r0 M phi(t) dt with phi(t) = atan2(-z_S, r_S) of the perturbed
    // edge tangent projected on the meridian plane, by an azimuthal trapezoid rule, against
    // K_n(moment) - K_n(no moment) on the edge unknowns a', c' (harmonic n = 3).
    use shell1d::Support;
    let mut p = ShellParams::reference_cap();
    p.elements = 10;
    p.support = Support::Free;
    p.edge_moment = 0.7;
    let m = ShellModel::new(p).unwrap();
    let u = deformed(&m);
    let mut q = m.params.clone();
    q.edge_moment = 0.0;
    let m0 = ShellModel::new(q).unwrap();
    let n = 3;
    let h = m.harmonic(n);
    let k = dense(h.ndof, &h.pattern, &m.harmonic_tangent(&h, &u, 0.0));
    let k0 = dense(h.ndof, &h.pattern, &m0.harmonic_tangent(&h, &u, 0.0));
    // The edge node's unknowns (a, a', b, b', c, c') are the last six.
    let (ia, ic) = (h.ndof - 5, h.ndof - 1);
    let e = m.n_elements() - 1;
    let a = m.element_dofs(e, &u);
    let (x, y) = (a[5], a[7]);
    let r0 = m.params.radius * m.params.theta.sin();
    let potential = |da: f64, dc: f64| -> f64 {
        let mpts = 64;
        (0..mpts)
            .map(|k| {
                let t = 2.0 * std::f64::consts::PI * k as f64 / mpts as f64;
                let cn = (n as f64 * t).cos();
                r0 * 0.7 * (-(y + dc * cn)).atan2(x + da * cn)
            })
            .sum::<f64>()
            * (2.0 * std::f64::consts::PI / mpts as f64)
    };
    let eps = 1e-4;
    let d2 = |fa: f64, fc: f64| {
        (potential(eps * fa, eps * fc) - 2.0 * potential(0.0, 0.0)
            + potential(-eps * fa, -eps * fc))
            / (eps * eps)
    };
    let kaa = k[ia][ia] - k0[ia][ia];
    let kcc = k[ic][ic] - k0[ic][ic];
    let kac = k[ia][ic] - k0[ia][ic];
    let fd = [
        d2(1.0, 0.0),
        d2(0.0, 1.0),
        0.5 * (d2(1.0, 1.0) - d2(1.0, 0.0) - d2(0.0, 1.0)),
    ];
    println!("K_3 edge moment: ({kaa:e}, {kcc:e}, {kac:e}) vs differences {fd:?}");
    for (kv, f) in [kaa, kcc, kac].iter().zip(fd) {
        assert!(
            (kv - f).abs() < 1e-5 * kaa.abs().max(kcc.abs()),
            "{kv} vs {f}"
        );
    }
}

/// The harmonic's structure depends on its key alone (so a sweep may build it once per
/// key): caps of other size, thickness, material and node positions with the same key
/// have the same dof map, pattern and scatter tables; another support or active region
/// (interface node) changes the key.
#[test]
fn harmonics_with_equal_keys_are_equal() {
    use shell1d::params::{Config, Support};
    let build = |radius: f64, h: f64, nu: f64, fraction: f64, support: Support| {
        let mut p = ShellParams::reference_cap().with_active(Config::Edge, fraction);
        (p.radius, p.h, p.nu, p.support, p.elements) = (radius, h, nu, support, 40);
        ShellModel::new(p).unwrap()
    };
    let a = build(25.0, 1.0, 0.5, 0.5, Support::Free);
    let b = build(12.0, 0.3, 0.3, 0.5, Support::Free);
    assert_ne!(a.nodes_s, b.nodes_s, "the two meshes differ in their nodes");
    for n in [0, 1, 2, 3, 7] {
        assert_eq!(a.harmonic_key(n), b.harmonic_key(n));
        assert_eq!(
            format!("{:?}", a.harmonic(n)),
            format!("{:?}", b.harmonic(n)),
            "n = {n}"
        );
    }
    let clamped = build(25.0, 1.0, 0.5, 0.5, Support::Clamped);
    let other_region = build(25.0, 1.0, 0.5, 0.3, Support::Free);
    for other in [&clamped, &other_region] {
        assert_ne!(a.harmonic_key(3), other.harmonic_key(3));
        assert_ne!(
            format!("{:?}", a.harmonic(3)),
            format!("{:?}", other.harmonic(3))
        );
    }
}

/// Every harmonic n >= 3 has harmonic 3's dof map (what a sweep's cache copies instead
/// of building): the same K_n stream as the map built for n itself, for every support
/// and with the split interface; below 3 the maps differ and nothing is renamed.
#[test]
fn harmonics_from_three_on_share_one_dof_map() {
    use shell1d::params::Support;
    for support in [Support::Free, Support::Hinged, Support::Clamped] {
        let mut p = ShellParams::reference_cap().with_active(shell1d::Config::Edge, 0.6);
        p.elements = 10;
        p.support = support;
        let m = ShellModel::new(p).unwrap();
        let u = deformed(&m);
        let three = m.harmonic(3);
        for n in [4, 7, 16] {
            let (own, renamed) = (m.harmonic(n), three.renamed(n).unwrap());
            assert_eq!(format!("{own:?}"), format!("{renamed:?}"), "n = {n}");
            let k = m.harmonic_tangents(&[own, renamed], &u, 0.05);
            assert_eq!(k[0], k[1]);
        }
        assert!(three.renamed(2).is_none() && m.harmonic(2).renamed(5).is_none());
        assert_ne!(
            format!("{:?}", m.harmonic(2).pattern),
            format!("{:?}", three.pattern)
        );
    }
}
