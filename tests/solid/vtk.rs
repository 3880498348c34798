//! The VTU/PVD output reads back (vtkio), with the counts and fields it promises, and the
//! projected stresses are right: Lame's hoop stress at the inner surface of a thick sphere.

use snapcap::output::solid_vtk::write_vtk;
use snapcap::solid::{default_settings, run_solid};
use solid2d::cap::SolidCapParams;
use vtkio::model::DataSet;

#[test]
fn vtu_and_pvd_read_back() {
    let p = SolidCapParams {
        n_merid: 16,
        ..SolidCapParams::reference_cap()
    };
    let mut s = default_settings(&p);
    s.stop_at_first_fold = true;
    let run = run_solid(p, &s, &mut |_| {}).unwrap();
    let dir = std::env::temp_dir().join(format!("snapcap-vtk-{}", std::process::id()));
    write_vtk(&run, &dir).unwrap();
    let m = &run.model.cap.model;
    for name in ["reference.vtu", "fold.vtu", "path_0000.vtu"] {
        let vtk = vtkio::Vtk::import(dir.join(name)).unwrap();
        let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
            panic!("{name}: not an unstructured grid")
        };
        let piece = pieces[0].load_piece_data(None).unwrap();
        assert_eq!(piece.num_points(), m.mesh.nodes.len(), "{name}");
        assert_eq!(piece.cells.types.len(), m.n_cells(), "{name}");
        let names = crate::common::point_data_names(&piece);
        for f in [
            "displacement",
            "pressure",
            "growth",
            "stress_rr",
            "stress_zz",
            "stress_rz",
            "stress_tt",
            "von_mises",
        ] {
            assert!(names.iter().any(|n| n == f), "{name}: no {f} in {names:?}");
        }
        assert_eq!(piece.data.cell.len(), 1);
    }
    let pvd = std::fs::read_to_string(dir.join("path.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), run.path.points.len());
    for q in 0..run.path.points.len() {
        assert!(dir.join(format!("path_{q:04}.vtu")).exists());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn projected_hoop_stress_matches_lame() {
    use solid2d::material::NeoHookean;
    use solid2d::mesh::{CapMeshSpec, Region};
    use solid2d::model::{BodySpec, LoadParameter, SolidModel};
    let (a, b, e, nu) = (1.0f64, 2.0f64, 3.0, 0.3);
    let spec = CapMeshSpec {
        radius: 1.5,
        h: 1.0,
        theta: std::f64::consts::PI,
        interface_psi: None,
        layer_zeta: None,
        n_thick: 8,
        n_merid: 32,
        grading: 0.0,
    };
    let mesh = spec.build(&|_| false);
    let ia = (0..mesh.nodes.len())
        .find(|&n| mesh.nodes[n][1].abs() < 1e-12 && (mesh.nodes[n][0] - a).abs() < 1e-12)
        .unwrap();
    let mat = move |_: Region| NeoHookean::from_young(e, nu);
    let m = SolidModel::new(
        mesh,
        &BodySpec {
            material: &mat,
            growth: &|_, _| 0.0,
        },
        LoadParameter::Pressure("inner_surface".into()),
        b,
        e,
    )
    .unwrap();
    let p = 1e-6 * e;
    let u = crate::common::linear_response(&m, p);
    let f = solid2d::fields::nodal_fields(&m, &u, 0.0);
    let lame_tt = p * a.powi(3) / (b.powi(3) - a.powi(3)) * (1.0 + b.powi(3) / (2.0 * a.powi(3)));
    let lame_rr = -p;
    let (tt, rr) = (f.stress[ia][3], f.stress[ia][0]);
    println!(
        "inner equator: stress_tt {tt:.6e} (Lame {lame_tt:.6e}), stress_rr {rr:.6e} (Lame {lame_rr:.6e})"
    );
    assert!((tt - lame_tt).abs() < 5e-3 * lame_tt.abs());
    assert!((rr - lame_rr).abs() < 2e-2 * lame_rr.abs());
}
