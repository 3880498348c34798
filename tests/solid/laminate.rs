//! GOAL: a general laminate (`[[stimulus.layers]]`, three or more layers, each with its E,
//! nu and eigenstrain per unit stimulus; `[[stimulus.passive_layers]]`) means the same
//! section in both models: the solid's free laminate plate curls with plate theory's
//! curvature; a two-layer list is the bilayer bit for bit; a passive laminate of one
//! modulus is the homogeneous passive region; the gmsh template puts every interface on
//! element edges as the built-in mesher does; bad laminates are refused naming the key.
//! REFERENCES: plate theory of a free laminate (N = 0, M = 0 for the strain eps0 + k zeta
//! against the layers' eigenstrains, biaxial moduli E/(1 - nu)): Timoshenko's bimetal
//! formula for two layers. REQUIRES: gmsh for the template test.

use snapcap::case::Case;
use snapcap::harness::{kappa_c, outcome_of};
use snapcap::record::{Model, ModelOutcome};
use snapcap::run::RunOptions;
use solid2d::cap::{Layer, SolidCap, SolidCapParams, Stimulus};

/// Three layers, inner to outer, with unequal moduli, Poisson ratios and eigenstrains.
fn three_layers() -> Vec<Layer> {
    vec![
        Layer {
            fraction: 0.4,
            e: 1.0,
            nu: 0.5,
            eigenstrain: 1.0,
        },
        Layer {
            fraction: 0.25,
            e: 0.5,
            nu: 0.4,
            eigenstrain: 0.2,
        },
        Layer {
            fraction: 0.35,
            e: 0.3,
            nu: 0.45,
            eigenstrain: -1.0,
        },
    ]
}

const THREE_LAYERS: &str = "[cap]\nR = 25.0\nh = 1.0\ntheta = 0.8\n[stimulus]\nkind = \"layers\"\n\
    [[stimulus.layers]]\nfraction = 0.4\nE = 1.0\neigenstrain = 1.0\n\
    [[stimulus.layers]]\nfraction = 0.25\nE = 0.5\nnu = 0.4\neigenstrain = 0.2\n\
    [[stimulus.layers]]\nfraction = 0.35\nE = 0.3\nnu = 0.45\neigenstrain = -1.0\n";

#[test]
fn a_free_laminate_curls_as_plate_theory_says() {
    // A nearly flat free disc (R = 1e4 mm, h = 1 mm, radius 20 mm) under a small stimulus:
    // the midsurface's curvature change against the laminate plate's (written out here,
    // independently of both models' implementations).
    let layers = three_layers();
    let h = 1.0;
    let (mut a, mut b, mut d, mut n, mut m) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let mut z0 = -0.5 * h;
    for l in &layers {
        let z1 = z0 + l.fraction * h;
        let eb = l.e / (1.0 - l.nu);
        a += eb * (z1 - z0);
        b += eb * (z1 * z1 - z0 * z0) / 2.0;
        d += eb * (z1.powi(3) - z0.powi(3)) / 3.0;
        n += eb * l.eigenstrain * (z1 - z0);
        m += eb * l.eigenstrain * (z1 * z1 - z0 * z0) / 2.0;
        z0 = z1;
    }
    let expected_per_unit = -(a * m - b * n) / (a * d - b * b);
    let p = SolidCapParams {
        radius: 1.0e4,
        h,
        theta: 0.002,
        theta_a: 0.002,
        n_thick: 6,
        n_merid: 20,
        grading: 0.0,
        stimulus: Stimulus::Layers {
            active: layers.clone(),
            passive: None,
        },
        ..SolidCapParams::reference_cap()
    };
    assert!((p.kappa_per_parameter() - expected_per_unit).abs() < 1e-14 * expected_per_unit);
    let cap = SolidCap::new(p).unwrap();
    // Every layer is meshed: cells in each, each layer's cells between its interfaces.
    let layers_meshed: std::collections::BTreeSet<usize> = cap
        .model
        .mesh
        .cells
        .iter()
        .map(|c| c.region.layer)
        .collect();
    assert_eq!(layers_meshed.len(), 3);
    let s = 1e-6;
    let measured = crate::cap::measured_curvature_change(cap.params.clone(), s);
    let expected = expected_per_unit * s;
    println!(
        "three layers: measured {measured:.6e}, plate theory {expected:.6e}, rel. diff {:.2e}",
        (measured - expected).abs() / expected
    );
    // The bilayer's test (tests/solid/cap.rs) holds its disc to the same 5e-3: the disc's
    // depth 0.2 and its finite radius/thickness 20 are the difference.
    assert!((measured - expected).abs() < 5e-3 * expected.abs());
}

fn case(text: &str) -> Case {
    Case::from_toml(text, "test").unwrap()
}

fn eps_c(model: Model, c: &Case) -> f64 {
    let o = RunOptions {
        error_estimates: false,
        keep_path: false,
        after_fold: false,
    };
    match outcome_of(model, c, &o) {
        ModelOutcome::Solved(r) => r.eps_c().expect("a laminate reports eps_c"),
        ModelOutcome::Failed { error } => panic!("{error}"),
    }
}

#[test]
fn a_two_layer_list_is_the_bilayer() {
    let bilayer = case(
        "[stimulus]\nkind = \"bilayer\"\nouter_fraction = 0.4\nE_outer = 0.23\nE_inner = 0.96\n[solid]\nn_merid = 16\n",
    );
    let list = case(
        "[stimulus]\nkind = \"layers\"\n\
         [[stimulus.layers]]\nfraction = 0.6\nE = 0.96\neigenstrain = 1.0\n\
         [[stimulus.layers]]\nfraction = 0.4\nE = 0.23\neigenstrain = -1.0\n[solid]\nn_merid = 16\n",
    );
    for m in [Model::Shell, Model::Solid] {
        let (a, b) = (eps_c(m, &bilayer), eps_c(m, &list));
        println!("{m:?}: bilayer eps_c {a:.12e}, layer list {b:.12e}");
        assert_eq!(a, b, "{m:?}");
        assert_eq!(kappa_c(m, &bilayer), kappa_c(m, &list), "{m:?}");
    }
}

#[test]
fn a_passive_laminate_of_one_modulus_is_the_homogeneous_passive_region() {
    let base = "[active]\nconfig = \"edge\"\nfraction = 0.5\n[stimulus]\nkind = \"bilayer\"\n[solid]\nn_merid = 16\n";
    let homogeneous = case(base);
    // The passive interface at the midsurface, where the built-in mesh has one anyway:
    // the same mesh, the same materials.
    let layered = case(&format!(
        "{base}[[stimulus.passive_layers]]\nfraction = 0.5\nE = 1.0\n[[stimulus.passive_layers]]\nfraction = 0.5\nE = 1.0\n"
    ));
    let stiff_outside = case(&format!(
        "{base}[[stimulus.passive_layers]]\nfraction = 0.5\nE = 1.0\n[[stimulus.passive_layers]]\nfraction = 0.5\nE = 3.0\n"
    ));
    for m in [Model::Shell, Model::Solid] {
        let (a, b, c) = (
            eps_c(m, &homogeneous),
            eps_c(m, &layered),
            eps_c(m, &stiff_outside),
        );
        println!(
            "{m:?}: homogeneous {a:.12e}, one-modulus laminate {b:.12e}, stiff outer layer {c:.12e}"
        );
        assert!((a - b).abs() < 1e-10 * a, "{m:?}");
        // The passive laminate is honoured: its stiffer outer layer changes eps_c (up:
        // the passive part resists the snap more).
        assert!(c > a * (1.0 + 1e-3), "{m:?}");
    }
}

#[test]
fn the_gmsh_template_meshes_every_layer() {
    // An edge-active three-layer cap with a two-layer passive region: the template's mesh
    // (every interface of both laminates on element edges) passes the user-mesh check
    // and gives the built-in mesher's eps_c within the two meshes' discretisation errors.
    let text = format!(
        "{THREE_LAYERS}[active]\nconfig = \"edge\"\nfraction = 0.5\n\
         [[stimulus.passive_layers]]\nfraction = 0.6\nE = 1.0\n[[stimulus.passive_layers]]\nfraction = 0.4\nE = 2.0\n\
         [solid]\nn_thick = 4\nn_merid = 40\n"
    );
    let builtin = case(&text);
    let gmsh = case(&format!("{text}mesher = \"gmsh\"\n"));
    let params = snapcap::models::solid::solid_params(&gmsh);
    let mesh = params
        .gmsh_mesh(solid2d::cap::GmshElements::Quad9)
        .expect("gmsh runs (apt-get install gmsh)");
    snapcap::models::solid::check_mesh(&mesh, &params)
        .expect("the template's layers are the case's");
    for active in [true, false] {
        let n = params.layers(active).unwrap().len();
        let found: std::collections::BTreeSet<usize> = mesh
            .cells
            .iter()
            .filter(|c| c.region.active == active)
            .map(|c| c.region.layer)
            .collect();
        assert_eq!(found, (0..n).collect(), "active {active}");
    }
    // A bilayer's mesh for this three-layer case is refused, naming the layer.
    let mut bilayer = params.clone();
    bilayer.stimulus = Stimulus::bilayer(0.5, 1.0, 1.0, 0.5);
    let other = bilayer
        .gmsh_mesh(solid2d::cap::GmshElements::Quad9)
        .unwrap();
    let e = snapcap::models::solid::check_mesh(&other, &params).unwrap_err();
    assert!(e.contains("layer"), "{e}");
    let (a, b) = (eps_c(Model::Solid, &builtin), eps_c(Model::Solid, &gmsh));
    println!(
        "eps_c built-in {a:.10e}, gmsh template {b:.10e}, rel. diff {:.2e}",
        (a - b).abs() / a
    );
    assert!((a - b).abs() < 1e-3 * a);
}

#[test]
fn bad_laminates_are_refused_naming_the_key() {
    let three = |edit: &str| THREE_LAYERS.replace("fraction = 0.35", edit);
    let cases: Vec<(String, &str, &str)> = vec![
        (three("fraction = 0.3"), "stimulus.layers", "sum to 0.95"),
        (three("fraction = -0.35"), "stimulus.layers[2].fraction", "0 < fraction"),
        (
            THREE_LAYERS.replace("E = 0.3", "E = -0.3"),
            "stimulus.layers[2].E",
            "E > 0",
        ),
        (
            THREE_LAYERS.replace("nu = 0.45", "nu = 0.7"),
            "stimulus.layers[2].nu",
            "-1 < nu <= 0.5",
        ),
        (
            THREE_LAYERS.replace("kind = \"layers\"", "kind = \"bilayer\""),
            "stimulus.layers",
            "only kind = \"layers\"",
        ),
        (
            "[stimulus]\nkind = \"layers\"\n".into(),
            "stimulus.layers",
            "needs the laminate",
        ),
        (
            "[stimulus]\nkind = \"layers\"\n[[stimulus.layers]]\nfraction = 0.5\nE = 1.0\neigenstrain = 1.0\n[[stimulus.layers]]\nfraction = 0.5\nE = 1.0\neigenstrain = 1.0\n".into(),
            "stimulus.layers",
            "do not bend",
        ),
        (
            "[stimulus]\nkind = \"bilayer\"\n[[stimulus.passive_layers]]\nfraction = 1.0\nE = 1.0\n".into(),
            "stimulus.passive_layers",
            "no passive region",
        ),
        (
            "[active]\nconfig = \"edge\"\nfraction = 0.5\n[stimulus]\nkind = \"bilayer\"\n[[stimulus.passive_layers]]\nfraction = 1.0\nE = 1.0\neigenstrain = 0.1\n".into(),
            "stimulus.passive_layers[0].eigenstrain",
            "does not take the stimulus",
        ),
        (
            "[active]\nconfig = \"edge\"\nfraction = 0.5\n[[stimulus.passive_layers]]\nfraction = 1.0\nE = 1.0\n".into(),
            "stimulus.passive_layers",
            "laminate stimulus",
        ),
        (
            format!("{THREE_LAYERS}[material]\nE_active = 2.0\n"),
            "material.E_active",
            "carry their own moduli",
        ),
        (
            "[stimulus]\nkind = \"layers\"\n[[stimulus.layers]]\nfraction = 0.5\nE = 1.0\neigenstrain = 1.0\n[[stimulus.layers]]\nfraction = 0.5\nE = 1.0\neigenstrain = -1.0\nthickness = 2\n".into(),
            "thickness",
            "unknown field",
        ),
    ];
    for (text, key, says) in &cases {
        let e = Case::from_toml(text, "bad").expect_err(key).to_string();
        println!("{key}: {e}");
        assert!(e.contains(key) && e.contains(says), "{key}: {e}");
    }
    // Ten layers: beyond the gmsh template's interfaces.
    let mut ten = String::from("[stimulus]\nkind = \"layers\"\n");
    for k in 0..10 {
        ten.push_str(&format!(
            "[[stimulus.layers]]\nfraction = 0.1\nE = 1.0\neigenstrain = {}\n",
            k as f64 / 10.0
        ));
    }
    let e = Case::from_toml(&ten, "ten").unwrap_err().to_string();
    assert!(e.contains("10 layers: allowed 1..=9"), "{e}");
    // A layer the solid's mesh cannot resolve (0.002 mm under 0.5 mm elements) is the
    // solid's refusal; the shell integrates any layer exactly and solves it.
    let thin = case(
        "[stimulus]\nkind = \"layers\"\n\
         [[stimulus.layers]]\nfraction = 0.998\nE = 1.0\neigenstrain = 0.0\n\
         [[stimulus.layers]]\nfraction = 0.002\nE = 1.0\neigenstrain = -1.0\n[solid]\nn_merid = 40\n",
    );
    let o = RunOptions {
        error_estimates: false,
        keep_path: false,
        after_fold: false,
    };
    match outcome_of(Model::Solid, &thin, &o) {
        ModelOutcome::Failed { error } => {
            println!("thin layer: {error}");
            assert!(
                error.contains("layer 2")
                    && error.contains("thinner than the mesh resolves")
                    && error.contains("n_merid >="),
                "{error}"
            );
        }
        ModelOutcome::Solved(_) => panic!("a 0.002 mm layer under 0.5 mm elements was accepted"),
    }
    assert!(matches!(
        outcome_of(Model::Shell, &thin, &o),
        ModelOutcome::Solved(_)
    ));
}
