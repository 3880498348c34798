//! The solid's path and fields sampled into records: the path table and the field frames
//! of the meridian section (point data `displacement` (u_r, 0, u_z) (mm), `pressure`
//! (Cauchy, MPa), `growth` g, `stress_rr`, `stress_zz`, `stress_rz`, `stress_tt`,
//! `von_mises` (Cauchy, MPa), recovered by [`solid2d::fields::nodal_fields`]; cell data
//! `region` (1 active, 0 passive, + 2 in the outer layer) and `kappa_path` (1/mm)).

use solid2d::fields::nodal_fields;
use solid2d::mesh::CellKind;

use super::{SolidProblem, symmetry};
use crate::continuation::Path;
use crate::model::CapModel;
use crate::record::fields::{
    CellShape, FieldArray, FieldFrame, MODE_AMPLITUDES, PathFields, StateTag,
};
use crate::record::{PathRow, PathTable};

impl SolidProblem {
    /// The path of a solid run as a table (every located fold among its rows): observables,
    /// energy, the tangent's inertia and, where the run's symmetry check is on, each
    /// harmonic's eigenvalue nearest zero up to the first fold (NaN past it).
    pub fn path_table(&self, path: &Path) -> PathTable {
        let mut check = (self.modes >= 2)
            .then(|| symmetry::SolidHarmonicCheck::of(self, (2..=self.modes).collect()).ok())
            .flatten();
        let kappa_per = self.kappa_per_parameter();
        let points = path.points_with_folds();
        let start_pivots = points.first().map_or(0, |q| q.negative_pivots);
        let mut before_fold = true;
        let rows = points
            .iter()
            .map(|q| {
                let lowest = match &mut check {
                    Some(c) if before_fold => c.lowest_eigenvalues(self, &q.u, q.lambda),
                    Some(_) => vec![f64::NAN; self.modes - 1],
                    None => Vec::new(),
                };
                before_fold &= !q.is_fold;
                PathRow {
                    s: q.s,
                    parameter: q.lambda,
                    kappa: kappa_per.map(|k| k * q.lambda),
                    observables: self.observe(&q.u),
                    energy: self.cap.model.energy(&q.u, q.lambda),
                    energy_parts: None,
                    negative_pivots: q.negative_pivots,
                    stable: q.negative_pivots <= start_pivots,
                    fold: q.is_fold,
                    lowest_eigenvalues: lowest,
                }
            })
            .collect();
        PathTable {
            parameter: self.parameter_label(),
            rows,
        }
    }

    /// The field frame of state `u` at `tag`: the section in the (x, z) plane at its
    /// reference place (warp by `displacement` to see it deformed), Qua9 cells as VTK's
    /// biquadratic quadrilaterals and Tri7 cells as quadratic triangles (their bubble node
    /// left out), with the fields of this module's header.
    pub fn frame(&self, u: &[f64], tag: StateTag) -> FieldFrame {
        let m = &self.cap.model;
        let f = nodal_fields(m, u, tag.parameter);
        let cells: Vec<(CellShape, Vec<usize>)> = m
            .mesh
            .cells
            .iter()
            .map(|c| match c.kind {
                CellKind::Quad9 => (CellShape::Quad9, c.nodes[..9].to_vec()),
                CellKind::Tri7 => (CellShape::Tri6, c.nodes[..6].to_vec()),
            })
            .collect();
        let region = m
            .mesh
            .cells
            .iter()
            .map(|c| (c.region.active as u8 as f64) + 2.0 * c.region.layer as f64)
            .collect();
        let stress = |k: usize| f.stress.iter().map(|v| v[k]).collect();
        FieldFrame {
            tag,
            radius: self.cap.params.radius,
            points: m.mesh.nodes.iter().map(|x| [x[0], 0.0, x[1]]).collect(),
            point_data: vec![
                FieldArray::vector(
                    "displacement",
                    f.displacement.iter().map(|d| [d[0], 0.0, d[1]]).collect(),
                ),
                FieldArray::scalar("pressure", f.pressure),
                FieldArray::scalar("growth", f.growth),
                FieldArray::scalar("stress_rr", stress(0)),
                FieldArray::scalar("stress_zz", stress(1)),
                FieldArray::scalar("stress_rz", stress(2)),
                FieldArray::scalar("stress_tt", stress(3)),
                FieldArray::scalar("von_mises", stress(4)),
            ],
            cell_data: vec![
                FieldArray::scalar("region", region),
                FieldArray::scalar("kappa_path", vec![tag.kappa; cells.len()]),
            ],
            cells,
            harmonic: None,
        }
    }

    /// The frames of a run: the reference, the first fold and every path point.
    pub fn path_fields(&self, path: &Path) -> PathFields {
        let u0 = self.cap.model.reference_state();
        PathFields {
            reference: self.frame(&u0, StateTag::START),
            fold: path
                .first_fold()
                .map(|f| self.frame(&f.u, self.tag(f.lambda, path.first_fold_arclength()))),
            points: path
                .points
                .iter()
                .map(|q| self.frame(&q.u, self.tag(q.lambda, q.s)))
                .collect(),
        }
    }

    /// The frame of bifurcation state `u` at parameter `lambda` carrying harmonic `n`'s
    /// mode, the amplitudes (a, b, c) at every mesh node. It lies between path points: no
    /// arclength of its own.
    pub fn mode_frame(&self, u: &[f64], lambda: f64, n: usize, abc: &[[f64; 3]]) -> FieldFrame {
        let mut frame = self.frame(u, self.tag(lambda, f64::NAN));
        frame
            .point_data
            .push(FieldArray::vector(MODE_AMPLITUDES, abc.to_vec()));
        frame.harmonic = Some(n);
        frame
    }
}
