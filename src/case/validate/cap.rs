//! `[cap]`, `[active]` and `[material]`: the geometry, the active region, the moduli.

use super::super::Case;
use super::super::error::{CaseError, invalid};
use super::super::limits::{self, short};
use super::{modulus, positive};

impl Case {
    /// `[cap]` and theta_a: R, h (and h/R), theta, the active region.
    pub(super) fn validate_cap(&self) -> Result<(), CaseError> {
        let c = &self.cap;
        use limits::*;
        positive("cap.R", c.radius, "mm")?;
        if c.radius > R_MAX {
            return Err(invalid(
                "cap.R",
                format!(
                    "{} is out of range: allowed R <= {} mm (energies ~ E R^3 would overflow)",
                    short(c.radius),
                    short(R_MAX)
                ),
            ));
        }
        positive("cap.h", c.h, "mm")?;
        if c.h >= c.radius {
            return Err(invalid(
                "cap.h",
                format!(
                    "{} is out of range: allowed h < R = {} (mm)",
                    short(c.h),
                    short(c.radius)
                ),
            ));
        }
        if c.h / c.radius < H_OVER_R_MIN {
            return Err(invalid(
                "cap.h",
                format!(
                    "{} is out of range: allowed h/R >= {} (thinner is beyond double precision: the membrane stiffness exceeds the bending stiffness by 12 (R/h)^2)",
                    short(c.h),
                    short(H_OVER_R_MIN)
                ),
            ));
        }
        if !(c.theta > 0.0 && c.theta < std::f64::consts::PI) {
            return Err(invalid(
                "cap.theta",
                format!(
                    "{} is out of range: allowed 0 < theta < pi (rad)",
                    short(c.theta)
                ),
            ));
        }
        self.theta_a()?;
        Ok(())
    }
    /// `[material]`: nu in (-1, 1/2], the moduli and their ratio.
    pub(super) fn validate_material(&self) -> Result<(), CaseError> {
        use limits::*;
        let m = &self.material;
        if !(m.nu > -1.0 && m.nu <= 0.5) {
            return Err(invalid(
                "material.nu",
                format!("{} is out of range: allowed -1 < nu <= 0.5", short(m.nu)),
            ));
        }
        modulus("material.E_active", m.e_active)?;
        modulus("material.E_passive", m.e_passive)?;
        let ratio = m.e_active / m.e_passive;
        if !(1.0 / E_RATIO_MAX..=E_RATIO_MAX).contains(&ratio) {
            return Err(invalid(
                "material.E_active",
                format!(
                    "E_active / E_passive = {} is out of range: allowed {} to {} (beyond, the tangent's conditioning loses the fold's digits)",
                    short(ratio),
                    short(1.0 / E_RATIO_MAX),
                    short(E_RATIO_MAX)
                ),
            ));
        }
        Ok(())
    }
    /// `active.profile`: a strictly increasing table in [0, theta], not all zero.
    pub(super) fn validate_profile(&self) -> Result<(), CaseError> {
        let c = &self.cap;
        if let Some(p) = &self.active.profile {
            if p.psi.len() != p.factor.len() || p.psi.len() < 2 {
                return Err(invalid(
                    "active.profile",
                    "psi and factor must have equal lengths of at least 2 (a piecewise linear table)",
                ));
            }
            if let Some(&x) = p.psi.iter().find(|&&x| !(0.0..=c.theta).contains(&x)) {
                return Err(invalid(
                    "active.profile",
                    format!(
                        "psi = {} is out of range: allowed 0 <= psi <= theta = {} (rad)",
                        short(x),
                        short(c.theta)
                    ),
                ));
            }
            if p.psi.iter().chain(&p.factor).any(|v| !v.is_finite()) {
                return Err(invalid("active.profile", "a non-finite entry"));
            }
            if let Some(w) = p.psi.windows(2).find(|w| w[1] <= w[0]) {
                return Err(invalid(
                    "active.profile",
                    format!(
                        "psi must increase strictly (found {} after {})",
                        short(w[1]),
                        short(w[0])
                    ),
                ));
            }
            if p.factor.iter().all(|&f| f == 0.0) {
                return Err(invalid(
                    "active.profile",
                    "every factor is 0: the stimulus would act nowhere",
                ));
            }
        }
        Ok(())
    }
}
