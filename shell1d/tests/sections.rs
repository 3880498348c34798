//! GOAL: the layered section (docs/MODEL.md §3, shell1d::strains::Section): its
//! stiffness and eigen-resultants are the through-thickness integrals, a homogeneous
//! section is today's Koiter energy, its free curvature is Timoshenko's, and the layered
//! cap's residual, tangent, d residual / d stimulus and K_0 are right.
//! REFERENCES: the integrals by Gauss-Legendre quadrature per layer (exact for the
//! polynomials, computed independently of the closed forms); docs/MODEL.md §3's energy;
//! Timoshenko's bimetal formula for unequal moduli and thicknesses (one nu).

#![allow(clippy::needless_range_loop)]

mod common;

use shell1d::strains::{Layer, Section, energy_density};
use shell1d::{ShellModel, ShellParams};

/// The source paper's pink/green pair (h = 1, halves), and a three-layer section with
/// unequal thicknesses, moduli, Poisson ratios and a linear eigenstrain in one layer.
fn pink_green() -> Vec<Layer> {
    vec![
        Layer {
            z0: -0.5,
            z1: 0.0,
            e: 0.96,
            nu: 0.5,
            phi0: 1.0,
            phi1: 0.0,
        },
        Layer {
            z0: 0.0,
            z1: 0.5,
            e: 0.23,
            nu: 0.5,
            phi0: -1.0,
            phi1: 0.0,
        },
    ]
}

fn three_layers() -> Vec<Layer> {
    vec![
        Layer {
            z0: -0.6,
            z1: -0.1,
            e: 2.0,
            nu: 0.3,
            phi0: 0.5,
            phi1: 0.0,
        },
        Layer {
            z0: -0.1,
            z1: 0.15,
            e: 0.7,
            nu: 0.45,
            phi0: 0.0,
            phi1: -2.0,
        },
        Layer {
            z0: 0.15,
            z1: 0.4,
            e: 1.3,
            nu: 0.2,
            phi0: -1.0,
            phi1: 0.0,
        },
    ]
}

/// ([A, B, D], N_e, M_e, w_e).
type Integrals = ([[[f64; 3]; 3]; 3], [f64; 2], [f64; 2], f64);

/// A, B, D, N_e, M_e, w_e by 3-point Gauss-Legendre per layer of the plane-stress
/// energy 1/2 (e + z k - s phi(z) (1, 1, 0)) . Q (e + z k - s phi (1, 1, 0)).
fn quadrature(layers: &[Layer]) -> Integrals {
    let g = [
        (-(0.6f64).sqrt(), 5.0 / 9.0),
        (0.0, 8.0 / 9.0),
        ((0.6f64).sqrt(), 5.0 / 9.0),
    ];
    let mut abd = [[[0.0; 3]; 3]; 3];
    let (mut ne, mut me, mut we) = ([0.0; 2], [0.0; 2], 0.0);
    for l in layers {
        let q = |i: usize, j: usize| {
            let c = l.e / (1.0 - l.nu * l.nu);
            match (i, j) {
                (0, 0) | (1, 1) => c,
                (0, 1) | (1, 0) => c * l.nu,
                (2, 2) => c * 2.0 * (1.0 - l.nu),
                _ => 0.0,
            }
        };
        let half = 0.5 * (l.z1 - l.z0);
        for (x, w) in g {
            let z = 0.5 * (l.z0 + l.z1) + half * x;
            let dz = w * half;
            let phi = l.phi0 + l.phi1 * z;
            for i in 0..3 {
                for j in 0..3 {
                    for (n, m) in abd.iter_mut().enumerate() {
                        m[i][j] += q(i, j) * z.powi(n as i32) * dz;
                    }
                }
            }
            for i in 0..2 {
                let qi = q(i, 0) + q(i, 1);
                ne[i] += qi * phi * dz;
                me[i] += qi * phi * z * dz;
            }
            we += (q(0, 0) + 2.0 * q(0, 1) + q(1, 1)) * phi * phi * dz;
        }
    }
    (abd, ne, me, we)
}

#[test]
fn stiffness_and_eigen_resultants_are_the_through_thickness_integrals() {
    for layers in [pink_green(), three_layers()] {
        let s = Section::layered(&layers);
        let (abd, ne, me, we) = quadrature(&layers);
        let scale = abd[0][0][0];
        for (got, want) in [(s.a, abd[0]), (s.b, abd[1]), (s.d, abd[2])] {
            for i in 0..3 {
                for j in 0..3 {
                    assert!(
                        (got[i][j] - want[i][j]).abs() < 1e-14 * scale,
                        "{got:?} {want:?}"
                    );
                }
            }
        }
        for i in 0..2 {
            assert!((s.n_e[i] - ne[i]).abs() < 1e-14 * scale);
            assert!((s.m_e[i] - me[i]).abs() < 1e-14 * scale);
        }
        assert!((s.w_e - we).abs() < 1e-14 * scale);
    }
    // The pink/green pair by hand: c = E / (1 - nu^2) = 4 E / 3; halves of 1/2.
    let s = Section::layered(&pink_green());
    let (cg, cp) = (0.96 * 4.0 / 3.0, 0.23 * 4.0 / 3.0);
    assert!((s.a[0][0] - 0.5 * (cg + cp)).abs() < 1e-15);
    assert!((s.b[0][0] - 0.125 * (cp - cg)).abs() < 1e-15);
    assert!((s.d[0][0] - (cg + cp) / 24.0).abs() < 1e-15);
    // N_e = Int c (1 + nu) phi = 1.5 (0.5 cg - 0.5 cp); M_e = 1.5 (-cg/8 - cp/8).
    assert!((s.n_e[0] - 1.5 * 0.5 * (cg - cp)).abs() < 1e-15);
    assert!((s.m_e[0] + 1.5 * (cg + cp) / 8.0).abs() < 1e-15);
}

/// One homogeneous layer under the gradient stimulus is docs/MODEL.md §3's energy.
#[test]
fn a_homogeneous_section_is_the_koiter_energy() {
    let (e, h, nu) = (1.7, 0.8, 0.35);
    let sec = Section::new(e, h, nu);
    let (c, d) = (
        e * h / (1.0 - nu * nu),
        e * h.powi(3) / (12.0 * (1.0 - nu * nu)),
    );
    for (k, strains) in [
        [0.01, -0.02, 0.3, -0.1],
        [-0.05, 0.03, -0.2, 0.4],
        [0.2, 0.1, 0.05, 0.02],
    ]
    .iter()
    .enumerate()
    {
        let kappa = 0.13 * k as f64 - 0.1;
        let [g_s, g_t, p_s, p_t] = *strains;
        let (bs, bt) = (p_s + kappa, p_t + kappa);
        let wm = c / 2.0 * (g_s * g_s + g_t * g_t + 2.0 * nu * g_s * g_t);
        let wb = d / 2.0 * (bs * bs + bt * bt + 2.0 * nu * bs * bt);
        let (m, b) = energy_density(strains, kappa, &sec);
        assert!((m - wm).abs() < 1e-14 * wm.abs().max(wb.abs()), "{m} {wm}");
        assert!((b - wb).abs() < 1e-14 * wm.abs().max(wb.abs()), "{b} {wb}");
    }
    assert!((sec.free_curvature() - 1.0).abs() < 1e-14);
}

/// Timoshenko (1925): kappa = 6 (2 eps)(1 + m)^2 / (h (3 (1 + m)^2 + (1 + m n)(m^2 + 1/(m n))))
/// for layers h1 (inner, +eps), h2 (outer, -eps), m = h1/h2, n = E1/E2, one nu (the
/// biaxial factors cancel).
#[test]
fn the_bilayer_section_curls_to_timoshenkos_curvature() {
    for (h, f, e_out, e_in, nu) in [
        (1.0, 0.5, 0.23, 0.96, 0.5),
        (1.0, 0.3, 0.23, 0.96, 0.5),
        (0.4, 0.7, 3.0, 0.5, 0.3),
        (2.0, 0.5, 1.0, 1.0, 0.0),
    ] {
        let zs = 0.5 * h - f * h;
        let layers = [
            Layer {
                z0: -0.5 * h,
                z1: zs,
                e: e_in,
                nu,
                phi0: 1.0,
                phi1: 0.0,
            },
            Layer {
                z0: zs,
                z1: 0.5 * h,
                e: e_out,
                nu,
                phi0: -1.0,
                phi1: 0.0,
            },
        ];
        let s = Section::layered(&layers);
        let (m, n) = ((1.0 - f) / f, e_in / e_out);
        let timoshenko = 12.0 * (1.0 + m).powi(2)
            / (h * (3.0 * (1.0 + m).powi(2) + (1.0 + m * n) * (m * m + 1.0 / (m * n))));
        let k = s.free_curvature();
        println!("h {h}, outer fraction {f}, E {e_out}/{e_in}: {k:.15} vs {timoshenko:.15}");
        assert!((k / timoshenko - 1.0).abs() < 1e-10);
        // The free state is stress free.
        let x = s.free_state();
        assert!(s.stresses_1d(&x, 1.0).iter().all(|v| v.abs() < 1e-12));
    }
}

fn layered_cap() -> ShellModel {
    let mut p = ShellParams::reference_cap().with_active(shell1d::Config::Edge, 0.5);
    p.elements = 12;
    p.e_passive = 0.7;
    p.active_layers = Some(three_layers());
    ShellModel::new(p).unwrap()
}

/// Residual = dE/du, tangent = dR/du and dR/ds by central differences on a layered
/// edge-active cap (three layers with coupling B != 0 and membrane eigenstrain).
#[test]
fn layered_cap_derivatives_match_differences() {
    let m = layered_cap();
    let n = m.ndof();
    let mut u = m.reference_state();
    let sc = m.unknown_scales().to_vec();
    for (i, v) in u.iter_mut().enumerate() {
        let amp = if sc[i] > 1.0 { 0.01 * sc[i] } else { 0.03 };
        *v += amp * (0.37 * i as f64).sin();
    }
    let s = 0.04;
    let residual = |u: &[f64], s: f64| {
        let mut r = vec![0.0; n];
        m.assemble(
            u,
            s,
            shell1d::Assembly {
                residual: Some(&mut r),
                tangent: None,
                residual_kappa: None,
            },
        );
        r
    };
    let k = common::dense_tangent(&m, &u, s);
    let mut rk = vec![0.0; n];
    m.assemble(
        &u,
        s,
        shell1d::Assembly {
            residual: None,
            tangent: None,
            residual_kappa: Some(&mut rk),
        },
    );
    let r = residual(&u, s);
    let rmax = r
        .iter()
        .zip(&sc)
        .map(|(a, c)| (a * c).abs())
        .fold(0.0, f64::max);
    let (mut wr, mut wk) = (0.0f64, 0.0f64);
    let kmax = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| (k[i][j] * sc[i] * sc[j]).abs())
        .fold(0.0, f64::max);
    for j in 0..n {
        let h = 1e-6 * sc[j];
        let (mut up, mut um) = (u.clone(), u.clone());
        up[j] += h;
        um[j] -= h;
        let de = (m.energy(&up, s) - m.energy(&um, s)) / (2.0 * h);
        wr = wr.max(((de - r[j]) * sc[j]).abs() / rmax);
        let (rp, rm) = (residual(&up, s), residual(&um, s));
        for i in 0..n {
            wk = wk.max((((rp[i] - rm[i]) / (2.0 * h) - k[i][j]) * sc[i] * sc[j]).abs() / kmax);
        }
    }
    let (rp, rm) = (residual(&u, s + 1e-6), residual(&u, s - 1e-6));
    let rkmax = rk
        .iter()
        .zip(&sc)
        .map(|(a, c)| (a * c).abs())
        .fold(0.0, f64::max);
    let wrk = (0..n)
        .map(|i| (((rp[i] - rm[i]) / 2e-6 - rk[i]) * sc[i]).abs() / rkmax)
        .fold(0.0, f64::max);
    println!("layered cap FD: residual {wr:.1e}, tangent {wk:.1e}, R_s {wrk:.1e}");
    assert!(
        wr < 1e-6 && wk < 1e-6 && wrk < 1e-6,
        "{wr:e} {wk:e} {wrk:e}"
    );
}

/// K_0 of a layered cap (the 2D density with the coupling terms) is its axisymmetric
/// tangent, at any state (a fully active cap: with an active/passive interface they agree
/// at equilibria only, the interface constraint's curvature term being K_n's own; see
/// tests/fourier.rs).
#[test]
fn k0_of_a_layered_cap_is_its_axisymmetric_tangent() {
    let mut p = ShellParams::reference_cap();
    p.elements = 12;
    p.active_layers = Some(three_layers());
    let m = ShellModel::new(p).unwrap();
    let mut u = m.reference_state();
    let sc = m.unknown_scales().to_vec();
    for (i, v) in u.iter_mut().enumerate() {
        let amp = if sc[i] > 1.0 { 0.01 * sc[i] } else { 0.03 };
        *v += amp * (0.29 * i as f64).cos();
    }
    let s = 0.04;
    let h = m.harmonic(0);
    let k0 = common::dense(h.ndof, &h.pattern, &m.harmonic_tangent(&h, &u, s));
    let kt = common::dense_tangent(&m, &u, s);
    let scale = kt.iter().flatten().map(|v| v.abs()).fold(0.0, f64::max);
    let worst = k0
        .iter()
        .zip(&kt)
        .flat_map(|(a, b)| a.iter().zip(b).map(|(p, q)| (p - q).abs()))
        .fold(0.0, f64::max);
    println!("layered K_0 vs tangent: {worst:e} of {scale:e}");
    assert!(worst < 1e-11 * scale);
}
