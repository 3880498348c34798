//! The shell's path, profile and fields sampled into records: the path table, the deformed
//! meridian at the start and the fold, and the field frames of the meridian (point data
//! thickness (mm), kappa (1/mm), rotation phi - psi (rad), stretch, strains g_s, g_t (-),
//! p_s, p_t (1/mm), resultants N_s, N_t (N/mm), M_s, M_t (N mm/mm) and displacement (mm))
//! that output writes and revolves.

use shell1d::{Assembly, FieldSample};

use super::{ShellProblem, symmetry};
use crate::continuation::Path;
use crate::model::CapModel;
use crate::record::fields::{
    CellShape, FieldArray, FieldFrame, MODE_AMPLITUDES, PathFields, StateTag,
};
use crate::record::{PathRow, PathTable, ProfileRow};

/// Samples per element on the meridian, in the profile and in the field frames.
pub const PER_ELEMENT: usize = 8;

impl ShellProblem {
    /// The path of a run as a table (every located fold among its rows,
    /// [`Path::points_with_folds`]): observables, energies, the tangent's inertia, and with
    /// the symmetry check on (`shell.modes` >= 2) the lowest eigenvalue of each harmonic
    /// K_n, n = 2..=modes.
    pub fn path_table(&self, path: &Path) -> PathTable {
        let m = &self.model;
        let modes = self.modes;
        let mut check = (modes >= 2).then(|| symmetry::HarmonicCheck::new(self, modes));
        let points = path.points_with_folds();
        let start_pivots = points.first().map_or(0, |q| q.negative_pivots);
        let rows = points
            .iter()
            .map(|q| {
                let e = m.assemble(
                    &q.u,
                    self.loads_at(q.lambda).0,
                    Assembly {
                        residual: None,
                        tangent: None,
                        residual_kappa: None,
                    },
                );
                // energy = CapModel::energy, split into its parts.
                PathRow {
                    s: q.s,
                    parameter: q.lambda,
                    kappa: self.kappa_per_parameter().map(|k| k * q.lambda),
                    observables: self.observe(&q.u),
                    energy: e.membrane + e.bending,
                    energy_parts: Some((e.membrane, e.bending)),
                    negative_pivots: q.negative_pivots,
                    stable: q.negative_pivots <= start_pivots,
                    fold: q.is_fold,
                    lowest_eigenvalues: check
                        .as_mut()
                        .map(|c| symmetry::lowest_eigenvalues(self, c, &q.u, q.lambda))
                        .unwrap_or_default(),
                }
            })
            .collect();
        PathTable {
            parameter: self.parameter_label(),
            rows,
        }
    }

    /// The deformed meridian at the start and at the fold (`snap`: its parameter and
    /// state), [`PER_ELEMENT`] points per element.
    pub fn profile_rows(&self, snap: Option<(f64, &[f64])>) -> Vec<ProfileRow> {
        let m = &self.model;
        let mut states = vec![("start", 0.0, m.reference_state())];
        if let Some((value, u)) = snap {
            states.push(("fold", value, u.to_vec()));
        }
        let mut rows = Vec::new();
        for (state, lambda, u) in states {
            rows.extend(m.meridian(&u, PER_ELEMENT).into_iter().map(|p| ProfileRow {
                state,
                parameter: lambda,
                kappa: self.kappa_at(lambda),
                s: p.s,
                psi: p.s / m.params.radius,
                r: p.r,
                z: p.z,
                phi: p.phi,
                stretch: p.lambda,
            }));
        }
        rows
    }

    fn samples(&self, u: &[f64], lambda: f64) -> Vec<FieldSample> {
        self.model
            .field_samples(u, self.loads_at(lambda).0, PER_ELEMENT)
    }

    /// The field frame of state `u` at `tag`: the deformed meridian as a polyline in the
    /// (x, z) plane with the point data of this module's header.
    pub fn frame(&self, u: &[f64], tag: StateTag) -> FieldFrame {
        let m = &self.model;
        let f = self.samples(u, tag.parameter);
        let reference = m.field_samples(&m.reference_state(), 0.0, PER_ELEMENT);
        let col = |g: &dyn Fn(&FieldSample) -> f64| f.iter().map(g).collect::<Vec<_>>();
        let scalar = |name: &str, g: &dyn Fn(&FieldSample) -> f64| FieldArray::scalar(name, col(g));
        let displacement = f
            .iter()
            .zip(&reference)
            .map(|(s, r)| [s.point.r - r.point.r, 0.0, s.point.z - r.point.z])
            .collect();
        FieldFrame {
            tag,
            radius: m.params.radius,
            points: f.iter().map(|s| [s.point.r, 0.0, s.point.z]).collect(),
            cells: vec![(CellShape::PolyLine, (0..f.len()).collect())],
            point_data: vec![
                FieldArray::vector("displacement", displacement),
                FieldArray::scalar("thickness", vec![m.params.h; f.len()]),
                scalar("kappa", &|s| s.kappa),
                scalar("rotation", &|s| s.rotation),
                scalar("stretch", &|s| s.point.lambda),
                scalar("g_s", &|s| s.strains[0]),
                scalar("g_t", &|s| s.strains[1]),
                scalar("p_s", &|s| s.strains[2]),
                scalar("p_t", &|s| s.strains[3]),
                scalar("N_s", &|s| s.resultants[0]),
                scalar("N_t", &|s| s.resultants[1]),
                scalar("M_s", &|s| s.resultants[2]),
                scalar("M_t", &|s| s.resultants[3]),
            ],
            cell_data: vec![],
            harmonic: None,
        }
    }

    /// The frames of a run: the reference, the fold (`snap`: its parameter and state) and
    /// every path point.
    pub fn path_fields(&self, path: &Path, snap: Option<(f64, &[f64])>) -> PathFields {
        let u0 = self.model.reference_state();
        PathFields {
            reference: self.frame(&u0, StateTag::START),
            fold: snap
                .map(|(value, u)| self.frame(u, self.tag(value, path.first_fold_arclength()))),
            points: path
                .points
                .iter()
                .map(|q| self.frame(&q.u, self.tag(q.lambda, q.s)))
                .collect(),
        }
    }

    /// The frame of bifurcation state `u` at parameter `lambda` carrying harmonic `n`'s
    /// mode: the state's frame with the amplitudes (a, b, c) of `local` (per element, the
    /// Hermite values a, a', b, b', c, c' at both ends) at the same samples. It lies
    /// between path points: no arclength of its own.
    pub fn mode_frame(&self, u: &[f64], lambda: f64, n: usize, local: &[Vec<f64>]) -> FieldFrame {
        let m = &self.model;
        let mut frame = self.frame(u, self.tag(lambda, f64::NAN));
        let mut abc = Vec::with_capacity(frame.points.len());
        for (e, ve) in local.iter().enumerate() {
            let le = m.element_length(e);
            let start = if e == 0 { 0 } else { 1 };
            for k in start..=PER_ELEMENT {
                let b = shell1d::hermite::hermite_basis(k as f64 / PER_ELEMENT as f64, le);
                let fv = |field: usize| {
                    b.n[0] * ve[2 * field]
                        + b.n[1] * ve[2 * field + 1]
                        + b.n[2] * ve[6 + 2 * field]
                        + b.n[3] * ve[6 + 2 * field + 1]
                };
                abc.push([fv(0), fv(1), fv(2)]);
            }
        }
        frame
            .point_data
            .push(FieldArray::vector(MODE_AMPLITUDES, abc));
        frame.harmonic = Some(n);
        frame
    }
}
