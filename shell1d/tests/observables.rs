//! Observables and the admissibility check on states with known answers.

use shell1d::{Config, NodeDofs, ShellModel, ShellParams};

fn mirror(m: &ShellModel, u: &[f64]) -> Vec<f64> {
    let mut v = u.to_vec();
    for nd in &m.node_dofs {
        match *nd {
            NodeDofs::Hermite { z, dz, .. } => {
                v[z] = 2.0 * m.params.radius - u[z];
                v[dz] = -u[dz];
            }
            NodeDofs::Interface { z, phi, .. } => {
                v[z] = 2.0 * m.params.radius - u[z];
                v[phi] = -u[phi];
            }
            _ => {}
        }
    }
    v
}

#[test]
fn reference_and_mirrored_caps() {
    let p = ShellParams::reference_cap().with_active(Config::Edge, 0.5);
    let m = ShellModel::new(p.clone()).unwrap();
    let u0 = m.reference_state();
    let o = m.observe(&u0);
    assert!(
        o.dbeta_out.abs() < 1e-14
            && o.dbeta_in.unwrap().abs() < 1e-14
            && o.apex_deflection.abs() < 1e-12
    );
    assert!(m.self_contact(&u0).is_none());
    // The mirror image: the edge tangent has turned by 2 theta, the interface's by
    // 2 psi_i, the apex has moved by twice the cap height.
    let um = mirror(&m, &u0);
    let o = m.observe(&um);
    let psi_i = p.theta - p.theta_a;
    let h0 = p.radius * (1.0 - p.theta.cos());
    assert!(
        (o.dbeta_out - 2.0 * p.theta).abs() < 1e-12,
        "{}",
        o.dbeta_out
    );
    assert!((o.dbeta_in.unwrap() - 2.0 * psi_i).abs() < 1e-12);
    assert!((o.apex_deflection - 2.0 * h0).abs() < 1e-12);
    assert!(
        m.self_contact(&um).is_none(),
        "the mirrored cap is a valid shape"
    );
}

#[test]
fn self_contact_is_detected() {
    let mut p = ShellParams::reference_cap();
    p.elements = 4;
    p.grading = 0.0;
    let m = ShellModel::new(p.clone()).unwrap();
    let rad = p.radius;
    // Pole (0, R) -> (10, R) -> (10, R+5) -> (5, R+5) -> (5, R-5): the last element
    // crosses the first.
    let pts = [
        (10.0, rad),
        (10.0, rad + 5.0),
        (5.0, rad + 5.0),
        (5.0, rad - 5.0),
    ];
    let mut u = m.reference_state();
    let mut prev = (0.0, rad);
    for (k, nd) in m.node_dofs.iter().skip(1).enumerate() {
        let NodeDofs::Hermite { r, dr, z, dz } = *nd else {
            unreachable!()
        };
        let (x, y) = pts[k];
        let (dx, dy) = (x - prev.0, y - prev.1);
        let l = (dx * dx + dy * dy).sqrt();
        u[r] = x;
        u[z] = y;
        u[dr] = dx / l;
        u[dz] = dy / l;
        prev = (x, y);
    }
    let why = m.self_contact(&u).expect("a crossing meridian");
    assert!(why.contains("crosses itself"), "{why}");
    // A meridian reaching the axis is caught as well.
    let mut u2 = m.reference_state();
    if let NodeDofs::Hermite { r, .. } = m.node_dofs[2] {
        u2[r] = -0.5;
    }
    assert!(m.self_contact(&u2).unwrap().contains("axis"));
}
