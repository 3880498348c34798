//! Case files: one cap, its active region, materials and discretisation, as TOML
//! (DESIGN.md, "Case files"). Every key is optional and defaults to the source paper's
//! reference cap; unknown keys are errors; every value is validated with the field named.

use serde::{Deserialize, Serialize};
use shell1d::{Config, ShellParams};
use thiserror::Error;

#[derive(Debug, Error)]
pub enum CaseError {
    #[error("cannot read case file {path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("case file {path} is not valid: {message}")]
    Parse { path: String, message: String },
    #[error("{field}: {message}")]
    Invalid { field: String, message: String },
}

/// Checks that a string key takes one of its allowed values, naming them otherwise.
fn one_of(field: &str, value: &str, allowed: &[&str]) -> Result<(), CaseError> {
    if allowed.contains(&value) {
        return Ok(());
    }
    let quoted: Vec<String> = allowed.iter().map(|a| format!("\"{a}\"")).collect();
    let list = match quoted.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        _ => quoted.join(""),
    };
    Err(invalid(
        field,
        format!("\"{value}\" is not allowed: use {list}"),
    ))
}

fn invalid(field: &str, message: impl Into<String>) -> CaseError {
    CaseError::Invalid {
        field: field.into(),
        message: message.into(),
    }
}

/// `[cap]`: the spherical cap.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct CapSection {
    /// Midsurface radius R (mm), > 0.
    #[serde(rename = "R")]
    pub radius: f64,
    /// Thickness h (mm), 0 < h < R.
    pub h: f64,
    /// Opening angle from the pole theta (rad), in (0, pi).
    pub theta: f64,
}

impl Default for CapSection {
    fn default() -> Self {
        CapSection {
            radius: 25.0,
            h: 1.0,
            theta: 0.8,
        }
    }
}

/// A stimulus shape kappa(psi) / kappa on the active region, piecewise linear.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ProfileSection {
    /// Colatitudes (rad), strictly increasing.
    pub psi: Vec<f64>,
    /// Shape factors at those colatitudes (dimensionless).
    pub factor: Vec<f64>,
}

/// `[active]`: where the stimulus acts.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct ActiveSection {
    /// "edge" | "bulk" | "full".
    pub config: String,
    /// Angular size of the active region (rad), 0 < theta_a <= theta.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub theta_a: Option<f64>,
    /// theta_a / theta, in (0, 1]; an alternative to theta_a.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fraction: Option<f64>,
    /// Optional non-uniform stimulus shape.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub profile: Option<ProfileSection>,
}

impl Default for ActiveSection {
    fn default() -> Self {
        ActiveSection {
            config: "full".into(),
            theta_a: None,
            fraction: None,
            profile: None,
        }
    }
}

/// `[material]`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct MaterialSection {
    /// Poisson ratio, in (-1, 0.5].
    pub nu: f64,
    /// Young's modulus of the active region (MPa), > 0.
    #[serde(rename = "E_active")]
    pub e_active: f64,
    /// Young's modulus of the passive region (MPa), > 0.
    #[serde(rename = "E_passive")]
    pub e_passive: f64,
}

impl Default for MaterialSection {
    fn default() -> Self {
        MaterialSection {
            nu: 0.5,
            e_active: 1.0,
            e_passive: 1.0,
        }
    }
}

/// `[stimulus]`: how the solid realises the stimulus (the shell always uses kappa).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct StimulusSection {
    /// "gradient" | "bilayer".
    pub kind: String,
    /// Bilayer: thickness fraction of the outer layer, in (0, 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub outer_fraction: Option<f64>,
    /// Bilayer: outer layer modulus (MPa).
    #[serde(rename = "E_outer", skip_serializing_if = "Option::is_none")]
    pub e_outer: Option<f64>,
    /// Bilayer: inner layer modulus (MPa).
    #[serde(rename = "E_inner", skip_serializing_if = "Option::is_none")]
    pub e_inner: Option<f64>,
}

impl Default for StimulusSection {
    fn default() -> Self {
        StimulusSection {
            kind: "gradient".into(),
            outer_fraction: None,
            e_outer: None,
            e_inner: None,
        }
    }
}

/// `[shell]`: discretisation of the shell model.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct ShellSection {
    /// Meridian elements, 2..=100000; by default 8 per boundary-layer width
    /// (8 theta / sqrt(h/R)), at least 24.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub elements: Option<usize>,
    /// Grading strength towards the edge and the interface, 0 (uniform) ..= 100.
    pub grading: f64,
    /// Gauss points per element, 1..=5.
    pub gauss_points: usize,
}

impl Default for ShellSection {
    fn default() -> Self {
        ShellSection {
            elements: None,
            grading: shell1d::DEFAULT_GRADING,
            gauss_points: 4,
        }
    }
}

/// `[solid]`: discretisation of the solid model.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct SolidSection {
    /// "builtin" | "gmsh".
    pub mesher: String,
    /// A user's MSH 4.1 file; overrides `mesher`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mesh: Option<String>,
    /// Elements through the thickness, 1..=64 (default 2; at least one per layer section).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub n_thick: Option<usize>,
    /// Elements along the meridian, 2..=10000 (default 10 theta/sqrt(h/R), at least 24).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub n_merid: Option<usize>,
    /// Grading towards the edge and the interface, 0 (uniform) ..= 100 (built-in mesher).
    pub grading: f64,
    /// gmsh mesher only: "quad9" | "quad8" | "tri6".
    pub gmsh_elements: String,
}

impl Default for SolidSection {
    fn default() -> Self {
        SolidSection {
            mesher: "builtin".into(),
            mesh: None,
            n_thick: None,
            n_merid: None,
            grading: 4.0,
            gmsh_elements: "quad9".into(),
        }
    }
}

/// `[load]`: mechanical loads of the shell, and what the path follows.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct LoadSection {
    /// What the path follows: "kappa" (default), "pressure" or "edge_moment".
    pub parameter: String,
    /// MPa on the outer surface, positive pushing inward; held when not the parameter.
    pub pressure: f64,
    /// "follower" (normal, deformed area) or "dead" (vertical, per unit projected area).
    pub pressure_kind: String,
    /// N mm/mm at the free or hinged edge, positive curling it up; held when not the parameter.
    pub edge_moment: f64,
}

impl Default for LoadSection {
    fn default() -> Self {
        LoadSection {
            parameter: "kappa".into(),
            pressure: 0.0,
            pressure_kind: "follower".into(),
            edge_moment: 0.0,
        }
    }
}

/// `[edge]`: the support of the edge.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct EdgeSection {
    /// "free" (default), "hinged" (edge position held) or "clamped" (position and tangent).
    pub support: String,
}

impl Default for EdgeSection {
    fn default() -> Self {
        EdgeSection {
            support: "free".into(),
        }
    }
}

/// `[path]`: path-following limits.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct PathSection {
    /// The path stops when |kappa R| exceeds this, > 0.
    #[serde(rename = "kappa_max_R")]
    pub kappa_max_r: f64,
    /// Largest number of continuation steps, >= 1.
    pub max_steps: usize,
}

impl Default for PathSection {
    fn default() -> Self {
        PathSection {
            kappa_max_r: 40.0,
            max_steps: 2000,
        }
    }
}

/// A whole case file.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Case {
    #[serde(default)]
    pub cap: CapSection,
    #[serde(default)]
    pub active: ActiveSection,
    #[serde(default)]
    pub material: MaterialSection,
    #[serde(default)]
    pub stimulus: StimulusSection,
    #[serde(default)]
    pub shell: ShellSection,
    #[serde(default)]
    pub solid: SolidSection,
    #[serde(default)]
    pub path: PathSection,
    #[serde(default)]
    pub load: LoadSection,
    #[serde(default)]
    pub edge: EdgeSection,
}

impl Case {
    /// Parses TOML text; `path` names the source in errors.
    pub fn from_toml(text: &str, path: &str) -> Result<Self, CaseError> {
        let case: Case = toml::from_str(text).map_err(|e| CaseError::Parse {
            path: path.into(),
            message: e.to_string(),
        })?;
        case.validate()?;
        Ok(case)
    }

    /// Reads and validates a case file.
    pub fn from_file(path: &str) -> Result<Self, CaseError> {
        let text = std::fs::read_to_string(path).map_err(|source| CaseError::Io {
            path: path.into(),
            source,
        })?;
        Self::from_toml(&text, path)
    }

    /// The configuration named in `[active] config`.
    pub fn config(&self) -> Result<Config, CaseError> {
        match self.active.config.as_str() {
            "edge" => Ok(Config::Edge),
            "bulk" => Ok(Config::Bulk),
            "full" => Ok(Config::Full),
            other => Err(invalid(
                "active.config",
                format!("\"{other}\" is not allowed: use \"edge\", \"bulk\" or \"full\""),
            )),
        }
    }

    /// theta_a (rad) from `theta_a` or `fraction`.
    pub fn theta_a(&self) -> Result<f64, CaseError> {
        let theta = self.cap.theta;
        match (self.config()?, self.active.theta_a, self.active.fraction) {
            (_, Some(_), Some(_)) => Err(invalid(
                "active.theta_a",
                "give either theta_a or fraction, not both",
            )),
            (_, Some(ta), None) => {
                if ta > 0.0 && ta <= theta {
                    Ok(ta)
                } else {
                    Err(invalid(
                        "active.theta_a",
                        format!(
                            "{ta} is out of range: allowed 0 < theta_a <= theta = {theta} (rad)"
                        ),
                    ))
                }
            }
            (_, None, Some(f)) => {
                if f > 0.0 && f <= 1.0 {
                    Ok(f * theta)
                } else {
                    Err(invalid(
                        "active.fraction",
                        format!("{f} is out of range: allowed 0 < fraction <= 1"),
                    ))
                }
            }
            (Config::Full, None, None) => Ok(theta),
            (_, None, None) => Err(invalid(
                "active.theta_a",
                "an edge or bulk region needs theta_a (rad) or fraction (theta_a / theta)",
            )),
        }
    }

    /// Checks every field; the first problem is reported with its field name.
    pub fn validate(&self) -> Result<(), CaseError> {
        let c = &self.cap;
        let pos = |field: &str, v: f64, unit: &str| {
            if v > 0.0 && v.is_finite() {
                Ok(())
            } else {
                Err(invalid(
                    field,
                    format!(
                        "{v} is out of range: allowed {} > 0 ({unit})",
                        field.rsplit('.').next().unwrap()
                    ),
                ))
            }
        };
        pos("cap.R", c.radius, "mm")?;
        pos("cap.h", c.h, "mm")?;
        if c.h >= c.radius {
            return Err(invalid(
                "cap.h",
                format!("{} is out of range: allowed h < R = {} (mm)", c.h, c.radius),
            ));
        }
        if !(c.theta > 0.0 && c.theta < std::f64::consts::PI) {
            return Err(invalid(
                "cap.theta",
                format!("{} is out of range: allowed 0 < theta < pi (rad)", c.theta),
            ));
        }
        self.theta_a()?;
        let m = &self.material;
        if !(m.nu > -1.0 && m.nu <= 0.5) {
            return Err(invalid(
                "material.nu",
                format!("{} is out of range: allowed -1 < nu <= 0.5", m.nu),
            ));
        }
        pos("material.E_active", m.e_active, "MPa")?;
        pos("material.E_passive", m.e_passive, "MPa")?;
        if let Some(p) = &self.active.profile
            && (p.psi.len() != p.factor.len() || p.psi.is_empty())
        {
            return Err(invalid(
                "active.profile",
                "psi and factor must be non-empty and of equal length",
            ));
        }
        one_of(
            "stimulus.kind",
            &self.stimulus.kind,
            &["gradient", "bilayer"],
        )?;
        if let Some(f) = self.stimulus.outer_fraction
            && !(f > 0.0 && f < 1.0)
        {
            return Err(invalid(
                "stimulus.outer_fraction",
                format!("{f} is out of range: allowed 0 < outer_fraction < 1"),
            ));
        }
        for (field, v) in [
            ("stimulus.E_outer", self.stimulus.e_outer),
            ("stimulus.E_inner", self.stimulus.e_inner),
        ] {
            if let Some(v) = v {
                pos(field, v, "MPa")?;
            }
        }
        one_of("solid.mesher", &self.solid.mesher, &["builtin", "gmsh"])?;
        one_of(
            "solid.gmsh_elements",
            &self.solid.gmsh_elements,
            &["quad9", "quad8", "tri6"],
        )?;
        if let Some(n) = self.solid.n_thick
            && !(1..=64).contains(&n)
        {
            return Err(invalid(
                "solid.n_thick",
                format!("{n} is out of range: allowed 1..=64"),
            ));
        }
        if let Some(n) = self.solid.n_merid
            && !(2..=10_000).contains(&n)
        {
            return Err(invalid(
                "solid.n_merid",
                format!("{n} is out of range: allowed 2..=10000"),
            ));
        }
        if !(0.0..=100.0).contains(&self.solid.grading) {
            return Err(invalid(
                "solid.grading",
                format!("{} is out of range: allowed 0..=100", self.solid.grading),
            ));
        }
        one_of(
            "load.parameter",
            &self.load.parameter,
            &["kappa", "pressure", "edge_moment"],
        )?;
        one_of(
            "load.pressure_kind",
            &self.load.pressure_kind,
            &["follower", "dead"],
        )?;
        one_of(
            "edge.support",
            &self.edge.support,
            &["free", "hinged", "clamped"],
        )?;
        if self.path.kappa_max_r.is_nan() || self.path.kappa_max_r <= 0.0 {
            return Err(invalid(
                "path.kappa_max_R",
                format!("{} is out of range: allowed > 0", self.path.kappa_max_r),
            ));
        }
        if self.path.max_steps == 0 {
            return Err(invalid("path.max_steps", "0 is out of range: allowed >= 1"));
        }
        self.shell_params().validate().map_err(|e| match e {
            shell1d::ParamError::OutOfRange {
                field,
                value,
                allowed,
            } => invalid(field, format!("{value} is out of range: allowed {allowed}")),
            shell1d::ParamError::Profile(m) => invalid("active.profile", m),
        })
    }

    /// The solid model's parameters (call after [`Case::validate`]). The bilayer's
    /// defaults are the source paper's pair: outer (pink) E = 0.23 MPa, inner (green)
    /// E = 0.96 MPa, equal halves.
    pub fn solid_params(&self) -> solid2d::cap::SolidCapParams {
        use solid2d::cap::{ActiveRegion, SolidCapParams, Stimulus};
        let config = match self.config().unwrap_or(Config::Full) {
            Config::Edge => ActiveRegion::Edge,
            Config::Bulk => ActiveRegion::Bulk,
            Config::Full => ActiveRegion::Full,
        };
        let stimulus = if self.stimulus.kind == "bilayer" {
            Stimulus::Bilayer {
                outer_fraction: self.stimulus.outer_fraction.unwrap_or(0.5),
                e_outer: self.stimulus.e_outer.unwrap_or(0.23),
                e_inner: self.stimulus.e_inner.unwrap_or(0.96),
            }
        } else {
            Stimulus::Gradient
        };
        let depth = self.cap.theta / (self.cap.h / self.cap.radius).sqrt();
        SolidCapParams {
            radius: self.cap.radius,
            h: self.cap.h,
            theta: self.cap.theta,
            config,
            theta_a: self.theta_a().unwrap_or(self.cap.theta),
            nu: self.material.nu,
            e_active: self.material.e_active,
            e_passive: self.material.e_passive,
            stimulus,
            n_thick: self.solid.n_thick.unwrap_or(2),
            n_merid: self
                .solid
                .n_merid
                .unwrap_or(((10.0 * depth).round() as usize).clamp(24, 2000)),
            grading: self.solid.grading,
        }
    }

    /// The shell model's parameters (call after [`Case::validate`]).
    pub fn shell_params(&self) -> ShellParams {
        let config = self.config().unwrap_or(Config::Full);
        ShellParams {
            radius: self.cap.radius,
            h: self.cap.h,
            theta: self.cap.theta,
            config,
            theta_a: self.theta_a().unwrap_or(self.cap.theta),
            nu: self.material.nu,
            e_active: self.material.e_active,
            e_passive: self.material.e_passive,
            profile: self.active.profile.as_ref().map(|p| {
                p.psi
                    .iter()
                    .copied()
                    .zip(p.factor.iter().copied())
                    .collect()
            }),
            elements: self.shell.elements.unwrap_or_else(|| {
                shell1d::default_elements(self.cap.radius, self.cap.h, self.cap.theta)
            }),
            grading: self.shell.grading,
            gauss_points: self.shell.gauss_points,
            support: match self.edge.support.as_str() {
                "hinged" => shell1d::Support::Hinged,
                "clamped" => shell1d::Support::Clamped,
                _ => shell1d::Support::Free,
            },
            pressure: self.load.pressure,
            pressure_kind: if self.load.pressure_kind == "dead" {
                shell1d::PressureKind::Dead
            } else {
                shell1d::PressureKind::Follower
            },
            edge_moment: self.load.edge_moment,
            parameter: match self.load.parameter.as_str() {
                "pressure" => shell1d::LoadParameter::Pressure,
                "edge_moment" => shell1d::LoadParameter::EdgeMoment,
                _ => shell1d::LoadParameter::Kappa,
            },
            continuous_stretch: false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_reference_cap_and_round_trip() {
        let c = Case::from_toml("", "empty").unwrap();
        assert_eq!(c.cap, CapSection::default());
        let text = toml::to_string_pretty(&c).unwrap();
        assert_eq!(Case::from_toml(&text, "rt").unwrap(), c);
    }

    #[test]
    fn errors_name_the_field() {
        let cases = [
            ("[cap]\nh = -1.0", "cap.h"),
            ("[cap]\nR = 0.0", "cap.R"),
            ("[cap]\ntheta = 3.5", "cap.theta"),
            (
                "[active]\nconfig = \"edge\"\ntheta_a = 0.9",
                "active.theta_a",
            ),
            (
                "[active]\nconfig = \"edge\"\ntheta_a = 0.0",
                "active.theta_a",
            ),
            ("[active]\nconfig = \"rim\"", "active.config"),
            ("[material]\nnu = 0.6", "material.nu"),
            ("[material]\nE_active = 0.0", "material.E_active"),
            ("[material]\nE_passive = -2.0", "material.E_passive"),
        ];
        for (text, field) in cases {
            let e = Case::from_toml(text, "t").unwrap_err().to_string();
            assert!(e.starts_with(field), "{text}: {e}");
        }
        let e = Case::from_toml("[cap]\nradius = 3.0", "t")
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown field") && e.contains("radius"), "{e}");
        let e = Case::from_toml("[cap\nR = 3", "t").unwrap_err().to_string();
        assert!(e.contains("not valid"), "{e}");
    }
}
