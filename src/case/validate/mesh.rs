//! `[shell]` and `[solid]` discretisation, the symmetry check, and `[path]`.

use super::super::Case;
use super::super::error::{CaseError, invalid};
use super::super::limits::{self};

impl Case {
    /// `solid.modes`: bounded, and only where the solid's K_n covers the loads.
    pub(super) fn validate_modes(&self) -> Result<(), CaseError> {
        if let Some(modes) = self.solid.modes {
            if modes > 64 {
                return Err(invalid(
                    "solid.modes",
                    format!("{modes} is out of range: allowed 0..=64"),
                ));
            }
            if modes >= 2 && self.has_stiff_loads() {
                return Err(invalid(
                    "solid.modes",
                    "the solid's symmetry check covers dead loads only (a follower pressure's load stiffness and an edge moment's second variation are not in its K_n): make the pressure dead, remove the edge moment, or set solid.modes = 0",
                ));
            }
        }
        Ok(())
    }
    /// `[shell]` and `[solid]` discretisation keys.
    pub(super) fn validate_mesh(&self) -> Result<(), CaseError> {
        let c = &self.cap;
        use limits::*;
        if let Some(n) = self.shell.elements {
            let length = c.radius * c.theta;
            let most = ((ELEMENTS_PER_THICKNESS * length / c.h).floor() as usize)
                .clamp(ELEMENTS_MIN, ELEMENTS_MAX);
            if !(ELEMENTS_MIN..=most).contains(&n) {
                return Err(invalid(
                    "shell.elements",
                    format!(
                        "{n} is out of range: allowed {ELEMENTS_MIN}..={most} (at least 8: the error estimate halves the mesh; at most one element per h/50 of meridian, {ELEMENTS_MAX} in all: shorter elements only add round-off)"
                    ),
                ));
            }
        }
        if !(GAUSS_MIN..=GAUSS_MAX).contains(&self.shell.gauss_points) {
            return Err(invalid(
                "shell.gauss_points",
                format!(
                    "{} is out of range: allowed {GAUSS_MIN}..={GAUSS_MAX} (fewer under-integrate the cubic Hermite element: zero-energy modes make kappa_c 4 to 100 times too small)",
                    self.shell.gauss_points
                ),
            ));
        }
        if let Some(n) = self.solid.n_thick
            && !(1..=64).contains(&n)
        {
            return Err(invalid(
                "solid.n_thick",
                format!("{n} is out of range: allowed 1..=64"),
            ));
        }
        if let Some(n) = self.solid.n_merid
            && !(N_MERID_MIN..=N_MERID_MAX).contains(&n)
        {
            return Err(invalid(
                "solid.n_merid",
                format!(
                    "{n} is out of range: allowed {N_MERID_MIN}..={N_MERID_MAX} (at least 8: the error estimate halves the meridian)"
                ),
            ));
        }
        if !(0.0..=100.0).contains(&self.solid.grading) {
            return Err(invalid(
                "solid.grading",
                format!(
                    "{} is out of range: allowed 0..=100",
                    short(self.solid.grading)
                ),
            ));
        }
        if !(0.0..=100.0).contains(&self.shell.grading) {
            return Err(invalid(
                "shell.grading",
                format!(
                    "{} is out of range: allowed 0..=100",
                    short(self.shell.grading)
                ),
            ));
        }
        Ok(())
    }
    /// `[path]`: kappa_max_R and max_steps.
    pub(super) fn validate_path(&self) -> Result<(), CaseError> {
        use limits::*;
        if !(self.path.kappa_max_r > 0.0 && self.path.kappa_max_r <= KAPPA_MAX_R_MAX) {
            return Err(invalid(
                "path.kappa_max_R",
                format!(
                    "{} is out of range: allowed 0 < kappa_max_R <= {} (kappa_c R is 1 to 10 over the caps studied)",
                    short(self.path.kappa_max_r),
                    short(KAPPA_MAX_R_MAX)
                ),
            ));
        }
        if !(1..=MAX_STEPS_MAX).contains(&self.path.max_steps) {
            return Err(invalid(
                "path.max_steps",
                format!(
                    "{} is out of range: allowed 1..={MAX_STEPS_MAX}",
                    self.path.max_steps
                ),
            ));
        }
        Ok(())
    }
}
