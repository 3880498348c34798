//! `[cap]`, `[active]` and `[material]`: the geometry, the active region, the moduli.

use super::super::Case;
use super::super::error::{CaseError, invalid};
use super::super::limits::{self, short};
use super::{modulus, positive, within};

impl Case {
    /// `[cap]` and theta_a: R, h (and h/R), theta, the active region.
    pub(super) fn validate_cap(&self) -> Result<(), CaseError> {
        let c = &self.cap;
        within("cap.R", "cap.R", c.radius)?;
        positive("cap.h", c.h, "mm")?;
        if !limits::of("cap.h / cap.R").admits(c.h / c.radius) {
            return Err(invalid(
                "cap.h",
                format!(
                    "h/R = {}",
                    limits::of("cap.h / cap.R").refusal(c.h / c.radius)
                ),
            ));
        }
        within("cap.theta", "cap.theta", c.theta)?;
        self.theta_a()?;
        Ok(())
    }
    /// `[material]`: nu in (-1, 1/2], the moduli and their ratio.
    pub(super) fn validate_material(&self) -> Result<(), CaseError> {
        let m = &self.material;
        within("material.nu", "material.nu", m.nu)?;
        modulus("material.E_active", m.e_active)?;
        modulus("material.E_passive", m.e_passive)?;
        let ratio = m.e_active / m.e_passive;
        let l = limits::of("material.E_active / E_passive");
        if !l.admits(ratio) {
            return Err(invalid(
                "material.E_active",
                format!("E_active / E_passive = {}", l.refusal(ratio)),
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
