//! Case files: one cap, its active region, materials, loads and discretisation, as TOML
//! (DESIGN.md, "Case files"). Every key is optional and defaults to the source paper's
//! reference cap; unknown keys are errors; every value is validated with the field named.
//!
//! A case is typed: the keys with a fixed set of values are enums ([`Choice`]), and a
//! wrong type or value is reported with its dotted field name (`active.config: "rim" is
//! not allowed: use "edge", "bulk" or "full"`) and its line. Command-line flags and sweep
//! axes change a case through one path: dotted-key overrides ([`Case::with_overrides`]).

use serde::{Deserialize, Serialize};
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

pub(crate) fn invalid(field: &str, message: impl Into<String>) -> CaseError {
    CaseError::Invalid {
        field: field.into(),
        message: message.into(),
    }
}

/// A case key whose value is one of a fixed set of names (serialised as the name).
pub trait Choice: Copy + PartialEq + Sized + 'static {
    /// The allowed names and their values.
    const NAMES: &'static [(&'static str, Self)];

    fn name(self) -> &'static str {
        Self::NAMES
            .iter()
            .find(|(_, v)| *v == self)
            .map(|(n, _)| *n)
            .expect("every value of a Choice is named")
    }

    fn from_name(name: &str) -> Option<Self> {
        Self::NAMES
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| *v)
    }

    /// "\"a\", \"b\" or \"c\"".
    fn allowed() -> String {
        let quoted: Vec<String> = Self::NAMES
            .iter()
            .map(|(n, _)| format!("\"{n}\""))
            .collect();
        match quoted.split_last() {
            Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
            _ => quoted.join(""),
        }
    }
}

/// Declares a [`Choice`] enum with its names, serialised as those names.
macro_rules! choice {
    ($(#[$m:meta])* $ty:ident { $($(#[$vm:meta])* $var:ident = $name:literal),+ $(,)? }) => {
        $(#[$m])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum $ty { $($(#[$vm])* $var),+ }
        impl Choice for $ty {
            const NAMES: &'static [(&'static str, Self)] = &[$(($name, $ty::$var)),+];
        }
        impl Serialize for $ty {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(self.name())
            }
        }
        impl<'de> Deserialize<'de> for $ty {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let text = String::deserialize(d)?;
                Self::from_name(&text).ok_or_else(|| {
                    serde::de::Error::custom(format!(
                        "\"{text}\" is not allowed: use {}",
                        Self::allowed()
                    ))
                })
            }
        }
        impl std::fmt::Display for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }
    };
}

choice!(
    /// Where the stimulus acts (MODEL.md section 1).
    ActiveConfig {
        /// Active for psi in [theta - theta_a, theta].
        Edge = "edge",
        /// Active for psi in [0, theta_a].
        Bulk = "bulk",
        /// The whole cap.
        Full = "full",
    }
);
choice!(
    /// How the solid realises the stimulus (MODEL.md section 4).
    StimulusKind {
        /// g = 1 - kappa zeta on the active region.
        Gradient = "gradient",
        /// Outer layer g = 1 - eps, inner g = 1 + eps, own moduli.
        Bilayer = "bilayer",
        /// A laminate of `[[stimulus.layers]]`, each layer g = 1 + eigenstrain s.
        Layers = "layers",
    }
);
choice!(
    /// How the solid's section is meshed.
    Mesher {
        Builtin = "builtin",
        Gmsh = "gmsh",
    }
);
choice!(
    /// The elements gmsh makes of the cap template.
    GmshElements {
        Quad9 = "quad9",
        Quad8 = "quad8",
        Tri6 = "tri6",
    }
);
choice!(
    /// The factorisation of the solid's tangent (`crate::linalg`).
    #[derive(Default)]
    SolverChoice {
        /// faer's sparse LDL^T from [`crate::solid::AUTO_SPARSE_DIM`] unknowns on or where
        /// the skyline's profile is large ([`crate::solid::AUTO_PROFILE_RATIO`]), else the
        /// skyline.
        #[default]
        Auto = "auto",
        /// Profile LDL^T in the mesh's own numbering.
        Skyline = "skyline",
        /// faer's supernodal LDL^T in a fill-reducing order.
        Sparse = "sparse",
    }
);
choice!(
    /// What the path follows.
    #[derive(Default)]
    LoadParameter {
        /// The natural-curvature stimulus kappa (1/mm).
        #[default]
        Kappa = "kappa",
        /// The pressure (MPa).
        Pressure = "pressure",
        /// The edge moment (N mm/mm).
        EdgeMoment = "edge_moment",
    }
);
choice!(
    /// How a pressure acts (follower by default).
    #[derive(Default)]
    PressureKind {
        /// Normal to the deformed surface, on the deformed area.
        #[default]
        Follower = "follower",
        /// Vertical, per unit projected reference area.
        Dead = "dead",
    }
);
choice!(
    /// The face of the cap a pressure acts on.
    #[derive(Default)]
    LoadSurface {
        /// rho = R + h/2: a positive pressure pushes towards the sphere's centre.
        #[default]
        Outer = "outer",
        /// rho = R - h/2: a positive pressure pushes away from it.
        Inner = "inner",
    }
);
choice!(
    /// The support of the edge.
    Support {
        Free = "free",
        /// Edge position held.
        Hinged = "hinged",
        /// Edge position and tangent held.
        Clamped = "clamped",
    }
);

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
    pub config: ActiveConfig,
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
            config: ActiveConfig::Full,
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
    pub kind: StimulusKind,
    /// Bilayer: thickness fraction of the outer layer, in (0, 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub outer_fraction: Option<f64>,
    /// Bilayer: outer layer modulus (MPa).
    #[serde(rename = "E_outer", skip_serializing_if = "Option::is_none")]
    pub e_outer: Option<f64>,
    /// Bilayer: inner layer modulus (MPa).
    #[serde(rename = "E_inner", skip_serializing_if = "Option::is_none")]
    pub e_inner: Option<f64>,
    /// The measured map from a physical quantity to the stimulus ([`crate::calibration`]):
    /// results then carry `stimulus_c`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub calibration: Option<crate::calibration::CalibrationSection>,
    /// `kind = "layers"`: the active region's laminate, listed from the inner face
    /// (rho = R - h/2) outwards.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub layers: Option<Vec<LayerSpec>>,
    /// A laminate stimulus' passive region as its own laminate (no eigenstrain), from
    /// the inner face outwards; without it the passive region is homogeneous (E_passive).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub passive_layers: Option<Vec<LayerSpec>>,
}

/// One layer of `[[stimulus.layers]]` / `[[stimulus.passive_layers]]`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LayerSpec {
    /// Its thickness as a fraction of h; the fractions sum to 1.
    pub fraction: f64,
    /// Young's modulus (MPa).
    #[serde(rename = "E")]
    pub e: f64,
    /// Poisson ratio (default material.nu).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nu: Option<f64>,
    /// The in-plane (shell) and isotropic (solid) eigenstrain per unit stimulus: the
    /// solid's growth g = 1 + eigenstrain s (a bilayer's outer layer is -1, its inner +1).
    /// Refused in passive layers.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub eigenstrain: Option<f64>,
}

/// A resolved layer: thickness fraction, E (MPa), nu, eigenstrain per unit stimulus.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ply {
    pub fraction: f64,
    pub e: f64,
    pub nu: f64,
    pub eigenstrain: f64,
}

impl Default for StimulusSection {
    fn default() -> Self {
        StimulusSection {
            kind: StimulusKind::Gradient,
            outer_fraction: None,
            e_outer: None,
            e_inner: None,
            calibration: None,
            layers: None,
            passive_layers: None,
        }
    }
}

/// `[shell]`: discretisation of the shell model.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct ShellSection {
    /// Meridian elements, 8..=min(20000, 50 R theta / h) ([`limits`]); by default 8 per
    /// boundary-layer width (8 theta / sqrt(h/R)), at least 24.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub elements: Option<usize>,
    /// Grading strength towards the edge and the interface, 0 (uniform) ..= 100.
    pub grading: f64,
    /// Gauss points per element, 3..=5.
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
    pub mesher: Mesher,
    /// A user's MSH 4.1 file; overrides `mesher`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mesh: Option<String>,
    /// Elements through the thickness, 1..=64 (default 2; at least one per layer section).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub n_thick: Option<usize>,
    /// Elements along the meridian, 8..=10000 (default 10 theta/sqrt(h/R), at least 24).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub n_merid: Option<usize>,
    /// Grading towards the edge and the interface, 0 (uniform) ..= 100 (built-in mesher).
    pub grading: f64,
    /// gmsh mesher only: "quad9" | "quad8" | "tri6".
    pub gmsh_elements: GmshElements,
    /// The tangent's factorisation: "auto" | "skyline" | "sparse" (same answers; speed).
    pub solver: SolverChoice,
    /// The solid's symmetry check up to harmonic `modes` (K_n of solid2d::harmonic,
    /// n = 2..=modes; 0: off). Unset: the shell's default
    /// ([`crate::stability::DEFAULT_MODES`]) where the check applies (no follower
    /// pressure, no edge moment), off elsewhere; set: refused where it cannot apply.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modes: Option<usize>,
    /// A general body (with `mesh`): each physical surface's material and growth. Empty:
    /// the mesh is the case's cap, by the naming convention of meshes/cap.geo.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub regions: Vec<RegionSection>,
    /// A general body: supports and loads by physical curve or point.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub boundaries: Vec<BoundarySection>,
    /// A general body: what to report besides the load factor at the first fold.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub observe: Option<ObserveSection>,
}

choice!(
    /// Named growth patterns of a body's region.
    GrowthName {
        /// No growth.
        None = "none",
        /// The cap's gradient stimulus about the sphere of radius `cap.R` centred at the
        /// origin: g = 1 - s (rho - R), so the path parameter s is kappa.
        Gradient = "gradient",
    }
);

/// A region's growth: a named pattern, or an isotropic eigenstrain per unit stimulus
/// (g = 1 + s value; a bilayer is two regions with -1 and +1, s then the mismatch eps).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum Growth {
    Eigenstrain(f64),
    Named(GrowthName),
}

impl Default for Growth {
    fn default() -> Self {
        Growth::Named(GrowthName::None)
    }
}

/// `[[solid.regions]]`: the material and growth of a physical surface of a body.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RegionSection {
    /// The physical surface's name in the mesh.
    pub group: String,
    /// Young's modulus (MPa).
    #[serde(rename = "E")]
    pub e: f64,
    /// Poisson ratio, -1 < nu <= 0.5.
    pub nu: f64,
    /// "none" (default), "gradient", or an eigenstrain per unit stimulus.
    #[serde(default)]
    pub growth: Growth,
}

choice!(
    /// What a body's boundary group does.
    BoundaryKind {
        /// u_r = 0 (a curve on R = 0).
        Axis = "axis",
        /// u_r = u_z = 0.
        Fixed = "fixed",
        /// u_r = 0, free along z.
        RollerR = "roller_r",
        /// u_z = 0, free along r.
        RollerZ = "roller_z",
        /// A pressure `value` (MPa) pushing into the body (a curve).
        Pressure = "pressure",
        /// A dead traction `traction = [t_r, t_z]` (MPa per unit reference area; a curve).
        Traction = "traction",
    }
);

/// `[[solid.boundaries]]`: a support or a load on a physical curve or point of a body.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BoundarySection {
    /// The physical curve's or point's name in the mesh.
    pub group: String,
    pub kind: BoundaryKind,
    /// pressure: MPa, pushing into the body.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub value: Option<f64>,
    /// pressure: "follower" (default) | "dead".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure_kind: Option<PressureKind>,
    /// traction: (t_r, t_z) in MPa.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub traction: Option<[f64; 2]>,
}

/// `[solid.observe]`: what a body reports along its path and at its first fold.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ObserveSection {
    /// A physical point whose displacement (u_r, u_z) is reported; its downward
    /// displacement -u_z is the record's `apex_deflection`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point: Option<String>,
    /// A physical curve whose mean rotation (counter-clockwise positive, rad) is reported
    /// as the record's `dbeta_out`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub curve: Option<String>,
}

impl Default for SolidSection {
    fn default() -> Self {
        SolidSection {
            mesher: Mesher::Builtin,
            mesh: None,
            n_thick: None,
            n_merid: None,
            grading: 4.0,
            gmsh_elements: GmshElements::Quad9,
            solver: SolverChoice::Auto,
            modes: None,
            regions: Vec::new(),
            boundaries: Vec::new(),
            observe: None,
        }
    }
}

/// `[load]`: mechanical loads of the shell, and what the path follows.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct LoadSection {
    /// What the path follows: "kappa" (default), "pressure" or "edge_moment".
    pub parameter: LoadParameter,
    /// MPa on the loaded face, positive pushing into the cap (inward on the outer face);
    /// held when not the parameter.
    pub pressure: f64,
    /// "follower" (normal, deformed area) or "dead" (vertical, per unit projected area).
    pub pressure_kind: PressureKind,
    /// The face the pressure acts on: "outer" (default) or "inner". The shell carries it
    /// on its midsurface, pushing the same way (the faces' offset of h/2 is a thick-shell
    /// effect the thin-shell reduction neglects).
    pub surface: LoadSurface,
    /// N mm/mm at the free or hinged edge, positive curling it up; held when not the parameter.
    pub edge_moment: f64,
}

impl Default for LoadSection {
    fn default() -> Self {
        LoadSection {
            parameter: LoadParameter::Kappa,
            pressure: 0.0,
            pressure_kind: PressureKind::default(),
            surface: LoadSurface::default(),
            edge_moment: 0.0,
        }
    }
}

/// `[edge]`: the support of the edge.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct EdgeSection {
    /// "free" (default), "hinged" (edge position held) or "clamped" (position and tangent).
    pub support: Support,
}

impl Default for EdgeSection {
    fn default() -> Self {
        EdgeSection {
            support: Support::Free,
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
    /// A general body whose path is a load factor (`load.parameter = "pressure"`: on its
    /// boundary loads) or a stimulus that is not kappa (regions with an eigenstrain per
    /// unit stimulus): the largest value followed, > 0 (1: the loads as given).
    pub load_factor_max: f64,
}

impl Default for PathSection {
    fn default() -> Self {
        PathSection {
            kappa_max_r: 40.0,
            max_steps: 2000,
            load_factor_max: 1.0,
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

/// A number in short form for messages: plain between 1e-4 and 1e6, scientific outside
/// (never hundreds of digits).
pub fn short(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-4..1e6).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// The limits of the case keys that are physics or numerics, each with its reason (the
/// errors quote them).
pub mod limits {
    /// Lengths in mm: R up to 1 km; beyond, energies ~ E R^3 approach overflow.
    pub const R_MAX: f64 = 1e6;
    /// h/R: thinner caps are beyond double precision, the membrane stiffness exceeding the
    /// bending stiffness by 12 (R/h)^2.
    pub const H_OVER_R_MIN: f64 = 1e-6;
    /// Moduli in MPa: 1 Pa to 1 TPa.
    pub const E_MIN: f64 = 1e-6;
    pub const E_MAX: f64 = 1e6;
    /// E_active / E_passive (the source paper studies 0.005 to 200): beyond 1e4 the
    /// tangent's conditioning loses the fold's digits.
    pub const E_RATIO_MAX: f64 = 1e4;
    /// Layers of a laminate section (the gmsh template takes LAYERS_MAX - 1 interfaces).
    pub const LAYERS_MAX: usize = 9;
    /// Shell elements: at least 8 (the error estimate halves the mesh, and each segment
    /// of the meridian needs two); at most one per h/50 of meridian (shorter elements add
    /// round-off and nothing a shell theory resolves), and 20000.
    pub const ELEMENTS_MIN: usize = 8;
    pub const ELEMENTS_PER_THICKNESS: f64 = 50.0;
    pub const ELEMENTS_MAX: usize = 20_000;
    /// Gauss points of the shell: fewer than 3 under-integrate the cubic Hermite element
    /// (zero-energy modes: kappa_c 4 to 100 times too small).
    pub const GAUSS_MIN: usize = 3;
    pub const GAUSS_MAX: usize = 5;
    /// Solid elements along the meridian: at least 8 (the error estimate halves them).
    pub const N_MERID_MIN: usize = 8;
    pub const N_MERID_MAX: usize = 10_000;
    /// The narrowest active or passive region, as a fraction of theta.
    pub const REGION_MIN: f64 = 1e-3;
    /// Path steps and range.
    pub const MAX_STEPS_MAX: usize = 1_000_000;
    pub const KAPPA_MAX_R_MAX: f64 = 1e4;
}

/// Line (1-based) of a byte offset in `text`.
fn line_of(text: &str, offset: usize) -> usize {
    1 + text[..offset.min(text.len())].matches('\n').count()
}

/// The field name and message of a deserialisation error (`where_` locates it for the
/// user: the file and line, or "override").
fn typed_error(e: serde_path_to_error::Error<toml::de::Error>, where_: &str) -> CaseError {
    let field = e.path().to_string();
    let inner = e.inner();
    let message = inner.message().trim().to_string();
    let field = if field == "." { "case".into() } else { field };
    invalid(&field, format!("{message} ({where_})"))
}

/// Case keys with a short name (the command-line flag's): `h` for `cap.h`. Python's
/// keyword arguments take these (`snapcap.shell(h=0.5)`), like the flags.
pub const SHORT_KEYS: &[(&str, &str)] = &[
    ("R", "cap.R"),
    ("h", "cap.h"),
    ("theta", "cap.theta"),
    ("config", "active.config"),
    ("theta_a", "active.theta_a"),
    ("fraction", "active.fraction"),
    ("nu", "material.nu"),
    ("E_active", "material.E_active"),
    ("E_passive", "material.E_passive"),
    ("stimulus", "stimulus.kind"),
    ("elements", "shell.elements"),
    ("grading", "shell.grading"),
    ("gauss_points", "shell.gauss_points"),
    ("n_thick", "solid.n_thick"),
    ("n_merid", "solid.n_merid"),
    ("mesher", "solid.mesher"),
    ("mesh", "solid.mesh"),
    ("solver", "solid.solver"),
    ("max_steps", "path.max_steps"),
    ("kappa_max_R", "path.kappa_max_R"),
];

/// The dotted key of a short name ([`SHORT_KEYS`]).
pub fn short_key(name: &str) -> Option<&'static str> {
    SHORT_KEYS.iter().find(|(s, _)| *s == name).map(|(_, k)| *k)
}

/// Sets the dotted key `key` ("cap.h") of a TOML table to `v`, creating tables on the way.
/// Setting one of `active.theta_a` / `active.fraction` removes the other, since they are
/// two ways of giving one size.
pub fn set_dotted(t: &mut toml::Table, key: &str, v: toml::Value) -> Result<(), CaseError> {
    let mut parts: Vec<&str> = key.split('.').collect();
    let last = parts.pop().unwrap_or_default();
    if parts.is_empty() || last.is_empty() || parts.iter().any(|p| p.is_empty()) {
        return Err(invalid(
            key,
            "not a dotted case key: use section.key, such as cap.h",
        ));
    }
    let mut cur = t;
    for p in &parts {
        // `name[i]`: the i-th table of an array of tables ([[solid.regions]]).
        if let Some((name, index)) = p.strip_suffix(']').and_then(|q| q.split_once('[')) {
            let i: usize = index
                .parse()
                .map_err(|_| invalid(key, format!("{p}: the index must be a number")))?;
            let array = cur
                .get_mut(name)
                .and_then(|v| v.as_array_mut())
                .ok_or_else(|| invalid(key, format!("{name} is not a list of tables")))?;
            let len = array.len();
            cur = array
                .get_mut(i)
                .ok_or_else(|| {
                    invalid(key, format!("{name} has {len} entries (indices 0..{len})"))
                })?
                .as_table_mut()
                .ok_or_else(|| invalid(key, format!("{name}[{i}] is not a table")))?;
            continue;
        }
        let entry = cur
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        cur = entry
            .as_table_mut()
            .ok_or_else(|| invalid(key, format!("{p} is not a table")))?;
    }
    if key == "active.fraction" {
        cur.remove("theta_a");
    } else if key == "active.theta_a" {
        cur.remove("fraction");
    }
    cur.insert(last.to_string(), v);
    Ok(())
}

/// Parses a command-line value as TOML (a number, boolean, string, array or inline table),
/// or as a bare string when it is not TOML (`edge` for `"edge"`).
pub fn parse_value(text: &str) -> toml::Value {
    let doc = format!("v = {text}");
    match doc.parse::<toml::Table>() {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or_else(|| toml::Value::String(text.into())),
        Err(_) => toml::Value::String(text.into()),
    }
}

impl Case {
    /// The solid's symmetry check's highest harmonic: `solid.modes` where set, else the
    /// shell's default where the check applies and 0 where it does not.
    pub fn solid_modes(&self) -> usize {
        match self.solid.modes {
            Some(m) => m,
            None if self.has_stiff_loads() => 0,
            None => crate::stability::DEFAULT_MODES,
        }
    }

    /// Whether a load has a second variation of its own (a follower pressure, an edge
    /// moment): the solid's harmonic check has none of it. Dead pressures and tractions
    /// are linear in the displacement in 3D too.
    pub fn has_stiff_loads(&self) -> bool {
        let follower = self.load.pressure_kind == PressureKind::Follower;
        (follower && (self.load.pressure != 0.0 || self.load.parameter == LoadParameter::Pressure))
            || self.load.edge_moment != 0.0
            || self.load.parameter == LoadParameter::EdgeMoment
            || self.solid.boundaries.iter().any(|b| {
                b.kind == BoundaryKind::Pressure
                    && b.pressure_kind.unwrap_or_default() == PressureKind::Follower
            })
    }

    /// Parses and validates TOML text; `path` names the source in errors.
    pub fn from_toml(text: &str, path: &str) -> Result<Self, CaseError> {
        let case = Self::parse(text, path)?;
        case.validate()?;
        Ok(case)
    }

    /// The case file `path` (the reference cap without one) with dotted-key overrides
    /// applied before validation, so that a flag may complete or correct the file.
    pub fn load(
        path: Option<&str>,
        overrides: &[(String, toml::Value)],
    ) -> Result<Self, CaseError> {
        let base = match path {
            Some(p) => {
                let text = std::fs::read_to_string(p).map_err(|source| CaseError::Io {
                    path: p.into(),
                    source,
                })?;
                Self::parse(&text, p)?
            }
            None => Case::default(),
        };
        base.with_overrides(overrides)
    }

    /// Parses TOML text into a case, with typed errors naming field and line, unvalidated.
    fn parse(text: &str, path: &str) -> Result<Self, CaseError> {
        let de = toml::Deserializer::parse(text).map_err(|e| CaseError::Parse {
            path: path.into(),
            message: e.to_string(),
        })?;
        let case: Case = serde_path_to_error::deserialize(de).map_err(|e| {
            let at = e
                .inner()
                .span()
                .map(|s| format!("{path} line {}", line_of(text, s.start)))
                .unwrap_or_else(|| path.to_string());
            typed_error(e, &at)
        })?;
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

    /// A case from a TOML table (a sweep's grid point, a case with overrides), validated;
    /// `source` names it in errors.
    pub fn from_table(t: toml::Table, source: &str) -> Result<Self, CaseError> {
        let case: Case = serde_path_to_error::deserialize(toml::Value::Table(t))
            .map_err(|e| typed_error(e, source))?;
        case.validate()?;
        Ok(case)
    }

    /// The case as a TOML table (absent optional keys stay absent).
    pub fn to_table(&self) -> toml::Table {
        match toml::Value::try_from(self) {
            Ok(toml::Value::Table(t)) => t,
            _ => unreachable!("a case serialises to a table"),
        }
    }

    /// The case with dotted-key overrides applied in order (the path command-line flags
    /// and sweep axes take), validated.
    pub fn with_overrides(&self, overrides: &[(String, toml::Value)]) -> Result<Self, CaseError> {
        let mut t = self.to_table();
        for (k, v) in overrides {
            set_dotted(&mut t, k, v.clone())?;
        }
        Self::from_table(t, "command-line override")
    }

    /// theta_a (rad) from `theta_a` or `fraction`, checked to leave both regions at least
    /// [`limits::REGION_MIN`] of theta wide (or theta_a = theta).
    pub fn theta_a(&self) -> Result<f64, CaseError> {
        let ta = self.theta_a_given()?;
        let theta = self.cap.theta;
        let f = ta / theta;
        if f < 1.0 && !(limits::REGION_MIN..=1.0 - limits::REGION_MIN).contains(&f) {
            return Err(invalid(
                if self.active.fraction.is_some() {
                    "active.fraction"
                } else {
                    "active.theta_a"
                },
                format!(
                    "theta_a / theta = {} leaves a region narrower than {} theta, far below the bending boundary layer and what a mesh resolves: allowed {} <= theta_a / theta <= {}, or 1 (config = \"full\")",
                    short(f),
                    short(limits::REGION_MIN),
                    short(limits::REGION_MIN),
                    short(1.0 - limits::REGION_MIN)
                ),
            ));
        }
        Ok(ta)
    }

    fn theta_a_given(&self) -> Result<f64, CaseError> {
        let theta = self.cap.theta;
        match (
            self.active.config,
            self.active.theta_a,
            self.active.fraction,
        ) {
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
                            "{} is out of range: allowed 0 < theta_a <= theta = {} (rad)",
                            short(ta),
                            short(theta)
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
                        format!("{} is out of range: allowed 0 < fraction <= 1", short(f)),
                    ))
                }
            }
            (ActiveConfig::Full, None, None) => Ok(theta),
            (_, None, None) => Err(invalid(
                "active.theta_a",
                "an edge or bulk region needs theta_a (rad) or fraction (theta_a / theta)",
            )),
        }
    }

    /// The rules of `[[stimulus.layers]]` and `[[stimulus.passive_layers]]`.
    fn validate_layers(&self) -> Result<(), CaseError> {
        use limits::*;
        let st = &self.stimulus;
        if st.kind == StimulusKind::Layers && st.layers.is_none() {
            return Err(invalid(
                "stimulus.layers",
                "kind = \"layers\" needs the laminate: [[stimulus.layers]] with fraction, E, eigenstrain (and nu) of each layer, from the inner face outwards",
            ));
        }
        if st.kind != StimulusKind::Layers && st.layers.is_some() {
            return Err(invalid(
                "stimulus.layers",
                format!(
                    "only kind = \"layers\" takes a layer list (stimulus.kind = \"{}\"): set kind = \"layers\" or remove [[stimulus.layers]]",
                    st.kind
                ),
            ));
        }
        if st.passive_layers.is_some() {
            if !self.is_laminate() {
                return Err(invalid(
                    "stimulus.passive_layers",
                    format!(
                        "a passive laminate goes with a laminate stimulus (kind = \"bilayer\" or \"layers\"), not kind = \"{}\"",
                        st.kind
                    ),
                ));
            }
            if self.active.config == ActiveConfig::Full {
                return Err(invalid(
                    "stimulus.passive_layers",
                    "active.config = \"full\" has no passive region: remove [[stimulus.passive_layers]] or choose edge or bulk",
                ));
            }
            if self.material.e_passive != MaterialSection::default().e_passive {
                return Err(invalid(
                    "material.E_passive",
                    "the passive region is the laminate [[stimulus.passive_layers]], whose layers carry their own E: remove material.E_passive",
                ));
            }
        }
        if self.is_laminate() && self.material.e_active != MaterialSection::default().e_active {
            return Err(invalid(
                "material.E_active",
                "the active region is a laminate whose layers carry their own moduli (E_outer/E_inner or [[stimulus.layers]]): remove material.E_active",
            ));
        }
        for (key, list, active) in [
            ("stimulus.layers", &st.layers, true),
            ("stimulus.passive_layers", &st.passive_layers, false),
        ] {
            let Some(list) = list else { continue };
            if list.is_empty() || list.len() > LAYERS_MAX {
                return Err(invalid(
                    key,
                    format!(
                        "{} layers: allowed 1..={LAYERS_MAX} (the gmsh template takes {} interfaces)",
                        list.len(),
                        LAYERS_MAX - 1
                    ),
                ));
            }
            for (i, l) in list.iter().enumerate() {
                let at = |f: &str| format!("{key}[{i}].{f}");
                if !(l.fraction.is_finite() && l.fraction > 0.0 && l.fraction <= 1.0) {
                    return Err(invalid(
                        &at("fraction"),
                        format!(
                            "{} is out of range: allowed 0 < fraction <= 1 (of h)",
                            short(l.fraction)
                        ),
                    ));
                }
                if !(l.e.is_finite() && l.e > 0.0) {
                    return Err(invalid(
                        &at("E"),
                        format!(
                            "{} is not a modulus: allowed E > 0 MPa ({} to {})",
                            short(l.e),
                            short(E_MIN),
                            short(E_MAX)
                        ),
                    ));
                }
                if !(E_MIN..=E_MAX).contains(&l.e) {
                    return Err(invalid(
                        &at("E"),
                        format!(
                            "{} is out of range: allowed {} <= E <= {} MPa",
                            short(l.e),
                            short(E_MIN),
                            short(E_MAX)
                        ),
                    ));
                }
                if let Some(nu) = l.nu
                    && !(nu > -1.0 && nu <= 0.5)
                {
                    return Err(invalid(
                        &at("nu"),
                        format!("{} is out of range: allowed -1 < nu <= 0.5", short(nu)),
                    ));
                }
                match (l.eigenstrain, active) {
                    (Some(e), true) if !e.is_finite() => {
                        return Err(invalid(&at("eigenstrain"), "must be a finite number"));
                    }
                    (Some(_), false) => {
                        return Err(invalid(
                            &at("eigenstrain"),
                            "a passive layer does not take the stimulus: remove its eigenstrain",
                        ));
                    }
                    _ => {}
                }
            }
            let sum: f64 = list.iter().map(|l| l.fraction).sum();
            if (sum - 1.0).abs() > 1e-9 {
                return Err(invalid(
                    key,
                    format!(
                        "the layers' fractions sum to {} (of h): they must sum to 1",
                        short(sum)
                    ),
                ));
            }
            let (lo, hi) = list
                .iter()
                .fold((f64::MAX, 0.0f64), |(a, b), l| (a.min(l.e), b.max(l.e)));
            if hi / lo > E_RATIO_MAX {
                return Err(invalid(
                    key,
                    format!(
                        "the layers' moduli span a ratio of {}: allowed up to {} (beyond, the tangent's conditioning loses the fold's digits)",
                        short(hi / lo),
                        short(E_RATIO_MAX)
                    ),
                ));
            }
        }
        if st.kind == StimulusKind::Layers {
            let plies = self.plies().unwrap_or_default();
            let k = crate::laminate::free_curvature(&plies, self.cap.h);
            if k.is_nan() || k.abs() * self.cap.radius <= 1e-12 {
                return Err(invalid(
                    "stimulus.layers",
                    "the layers' eigenstrains do not bend the free laminate (its natural curvature per unit stimulus is 0): a uniform or symmetric eigenstrain only swells the cap; give the layers different eigenstrains, asymmetric about the midsurface's stiffness centre",
                ));
            }
        }
        Ok(())
    }

    /// theta_a of a valid case (theta for the full cap).
    pub fn theta_a_eff(&self) -> f64 {
        match self.active.config {
            ActiveConfig::Full => self.cap.theta,
            _ => self.theta_a().unwrap_or(self.cap.theta),
        }
    }

    /// The bilayer of the case: (outer thickness fraction, E_outer, E_inner) (-, MPa, MPa),
    /// defaulting to the source paper's pair (pink E = 0.23 MPa outside, green E = 0.96 MPa
    /// inside, equal halves).
    pub fn bilayer_layers(&self) -> (f64, f64, f64) {
        let s = &self.stimulus;
        (
            s.outer_fraction.unwrap_or(0.5),
            s.e_outer.unwrap_or(0.23),
            s.e_inner.unwrap_or(0.96),
        )
    }

    /// Whether the stimulus is a laminate's mismatch (a bilayer or `[[stimulus.layers]]`):
    /// the path parameter is then the stimulus s (eps for a bilayer), kappa_c the free
    /// laminate's curvature at s_c.
    pub fn is_laminate(&self) -> bool {
        matches!(
            self.stimulus.kind,
            StimulusKind::Bilayer | StimulusKind::Layers
        )
    }

    /// The active region's laminate, from the inner face outwards (None for the
    /// gradient): a bilayer is two plies (inner E_inner, +1; outer E_outer, -1).
    pub fn plies(&self) -> Option<Vec<Ply>> {
        let nu = self.material.nu;
        match self.stimulus.kind {
            StimulusKind::Gradient => None,
            StimulusKind::Bilayer => {
                let (f, eo, ei) = self.bilayer_layers();
                Some(vec![
                    Ply {
                        fraction: 1.0 - f,
                        e: ei,
                        nu,
                        eigenstrain: 1.0,
                    },
                    Ply {
                        fraction: f,
                        e: eo,
                        nu,
                        eigenstrain: -1.0,
                    },
                ])
            }
            StimulusKind::Layers => Some(Self::resolve(
                self.stimulus.layers.as_deref().unwrap_or(&[]),
                nu,
            )),
        }
    }

    /// The passive region's laminate, if the case gives one.
    pub fn passive_plies(&self) -> Option<Vec<Ply>> {
        self.stimulus
            .passive_layers
            .as_deref()
            .map(|l| Self::resolve(l, self.material.nu))
    }

    fn resolve(layers: &[LayerSpec], nu: f64) -> Vec<Ply> {
        layers
            .iter()
            .map(|l| Ply {
                fraction: l.fraction,
                e: l.e,
                nu: l.nu.unwrap_or(nu),
                eigenstrain: l.eigenstrain.unwrap_or(0.0),
            })
            .collect()
    }

    /// The same cap with the whole cap active and a uniform stimulus: the reference
    /// kappa_c^full of MODEL.md section 2 is this twin's kappa_c.
    pub fn fully_active(&self) -> Case {
        let mut c = self.clone();
        c.active = ActiveSection::default();
        c
    }

    /// Checks every field; the first problem is reported with its field name.
    pub fn validate(&self) -> Result<(), CaseError> {
        let c = &self.cap;
        use limits::*;
        let pos = |field: &str, v: f64, unit: &str| {
            if v > 0.0 && v.is_finite() {
                Ok(())
            } else {
                Err(invalid(
                    field,
                    format!(
                        "{} is out of range: allowed {} > 0 ({unit})",
                        short(v),
                        field.rsplit('.').next().unwrap_or(field)
                    ),
                ))
            }
        };
        let modulus = |field: &str, v: f64| {
            pos(field, v, "MPa")?;
            if (E_MIN..=E_MAX).contains(&v) {
                Ok(())
            } else {
                Err(invalid(
                    field,
                    format!(
                        "{} is out of range: allowed {} <= E <= {} MPa (1 Pa to 1 TPa)",
                        short(v),
                        short(E_MIN),
                        short(E_MAX)
                    ),
                ))
            }
        };
        pos("cap.R", c.radius, "mm")?;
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
        pos("cap.h", c.h, "mm")?;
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
        self.validate_layers()?;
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
        if self.stimulus.kind != StimulusKind::Bilayer {
            for (field, set) in [
                (
                    "stimulus.outer_fraction",
                    self.stimulus.outer_fraction.is_some(),
                ),
                ("stimulus.E_outer", self.stimulus.e_outer.is_some()),
                ("stimulus.E_inner", self.stimulus.e_inner.is_some()),
            ] {
                if set {
                    return Err(invalid(
                        field,
                        format!(
                            "only a bilayer has layers (stimulus.kind = \"{}\"): set kind = \"bilayer\" or remove {field}",
                            self.stimulus.kind
                        ),
                    ));
                }
            }
        }
        if let Some(f) = self.stimulus.outer_fraction
            && !(f > 0.0 && f < 1.0)
        {
            return Err(invalid(
                "stimulus.outer_fraction",
                format!(
                    "{} is out of range: allowed 0 < outer_fraction < 1",
                    short(f)
                ),
            ));
        }
        for (field, v) in [
            ("stimulus.E_outer", self.stimulus.e_outer),
            ("stimulus.E_inner", self.stimulus.e_inner),
        ] {
            if let Some(v) = v {
                modulus(field, v)?;
            }
        }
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
        if !(0.0..=100.0).contains(&self.shell.grading) {
            return Err(invalid(
                "shell.grading",
                format!(
                    "{} is out of range: allowed 0..=100",
                    short(self.shell.grading)
                ),
            ));
        }
        for (field, v, unit) in [
            ("load.pressure", self.load.pressure, "MPa"),
            ("load.edge_moment", self.load.edge_moment, "N mm/mm"),
        ] {
            if !v.is_finite() {
                return Err(invalid(
                    field,
                    format!(
                        "{} is out of range: allowed a finite value ({unit})",
                        short(v)
                    ),
                ));
            }
        }
        if self.edge.support == Support::Clamped
            && (self.load.edge_moment != 0.0 || self.load.parameter == LoadParameter::EdgeMoment)
        {
            return Err(invalid(
                "load.edge_moment",
                "a clamped edge takes no edge moment: use edge.support = \"free\" or \"hinged\"",
            ));
        }
        self.validate_loads()?;
        if let Some(c) = &self.stimulus.calibration {
            if self.load.parameter != LoadParameter::Kappa {
                return Err(invalid(
                    "stimulus.calibration",
                    format!(
                        "maps the stimulus, but the path follows a load (load.parameter = \"{}\"): remove it or follow the stimulus",
                        self.load.parameter
                    ),
                ));
            }
            c.validate(self.is_laminate())?;
        }
        self.validate_body()
    }

    /// Why `model` refuses a cap case's `path.load_factor_max` (a general body's range),
    /// if it is set.
    pub fn load_factor_refusal(&self, model: &str) -> Option<String> {
        (!self.is_body() && self.path.load_factor_max != PathSection::default().load_factor_max)
            .then(|| format!(
                "path.load_factor_max = {}: the {model} follows a cap, whose range is path.kappa_max_R (the stimulus) or 4 times the classical load (pressure, edge moment); load_factor_max is a general body's",
                short(self.path.load_factor_max)
            ))
    }

    /// Whether the case is a general body (`[[solid.regions]]` given).
    pub fn is_body(&self) -> bool {
        !self.solid.regions.is_empty()
    }

    /// A body's bindings (their meshes' groups are checked when the mesh is read): a
    /// mesh file, a material for each region, the fields each boundary kind needs and
    /// no other, and none of the cap's own keys (they would be ignored).
    fn validate_body(&self) -> Result<(), CaseError> {
        let s = &self.solid;
        let lf = self.path.load_factor_max;
        if !(lf > 0.0 && lf.is_finite()) {
            return Err(invalid(
                "path.load_factor_max",
                format!("{} is out of range: allowed > 0", short(lf)),
            ));
        }
        if !self.is_body() {
            for (key, set) in [
                ("solid.boundaries", !s.boundaries.is_empty()),
                ("solid.observe", s.observe.is_some()),
            ] {
                if set {
                    return Err(invalid(
                        key,
                        "binds a general body, which needs [[solid.regions]] (a material per physical surface) and solid.mesh",
                    ));
                }
            }
            return Ok(());
        }
        if s.mesh.is_none() {
            return Err(invalid(
                "solid.regions",
                "a general body needs its mesh: set solid.mesh = \"body.msh\"",
            ));
        }
        let d = Case::default();
        let cap_keys: [(&str, bool); 15] = [
            ("active", self.active != d.active),
            ("material", self.material != d.material),
            ("stimulus", self.stimulus != d.stimulus),
            ("edge.support", self.edge != d.edge),
            ("load.pressure", self.load.pressure != 0.0),
            ("load.edge_moment", self.load.edge_moment != 0.0),
            (
                "load.pressure_kind",
                self.load.pressure_kind != d.load.pressure_kind,
            ),
            ("load.surface", self.load.surface != d.load.surface),
            ("solid.mesher", s.mesher != d.solid.mesher),
            (
                "solid.gmsh_elements",
                s.gmsh_elements != d.solid.gmsh_elements,
            ),
            ("solid.n_thick", s.n_thick.is_some()),
            ("solid.n_merid", s.n_merid.is_some()),
            ("solid.grading", s.grading != d.solid.grading),
            ("cap.h", self.cap.h != d.cap.h),
            ("cap.theta", self.cap.theta != d.cap.theta),
        ];
        if let Some((key, _)) = cap_keys.iter().find(|k| k.1) {
            return Err(invalid(
                key,
                "is a key of the cap; a general body takes its materials from [[solid.regions]], its supports and loads from [[solid.boundaries]] and its mesh from solid.mesh: remove it",
            ));
        }
        if self.load.parameter == LoadParameter::EdgeMoment {
            return Err(invalid(
                "load.parameter",
                "\"edge_moment\": a general body has no edge moment; use \"kappa\" (the regions' growth) or \"pressure\" (the boundaries' loads as a load factor)",
            ));
        }
        let mut seen = std::collections::BTreeSet::new();
        for (k, r) in s.regions.iter().enumerate() {
            let at = |f: &str| format!("solid.regions[{k}].{f}");
            if !seen.insert(r.group.clone()) {
                return Err(invalid(
                    &at("group"),
                    format!("\"{}\" is bound twice", r.group),
                ));
            }
            if !(r.e > 0.0 && r.e.is_finite()) {
                return Err(invalid(
                    &at("E"),
                    format!("{} is out of range: allowed E > 0 (MPa)", short(r.e)),
                ));
            }
            if !(r.nu > -1.0 && r.nu <= 0.5) {
                return Err(invalid(
                    &at("nu"),
                    format!("{} is out of range: allowed -1 < nu <= 0.5", short(r.nu)),
                ));
            }
            if let Growth::Eigenstrain(v) = r.growth
                && !v.is_finite()
            {
                return Err(invalid(
                    &at("growth"),
                    "a finite eigenstrain per unit stimulus",
                ));
            }
        }
        for (k, b) in s.boundaries.iter().enumerate() {
            let at = |f: &str| format!("solid.boundaries[{k}].{f}");
            let needs = |field: &str, given: bool, kind: BoundaryKind| -> Result<(), CaseError> {
                let wanted = matches!(
                    (field, kind),
                    ("value" | "pressure_kind", BoundaryKind::Pressure)
                        | ("traction", BoundaryKind::Traction)
                );
                match (given, wanted, field) {
                    (false, true, "value" | "traction") => Err(invalid(
                        &at(field),
                        format!("a {kind} boundary needs {field}"),
                    )),
                    (true, false, _) => Err(invalid(
                        &at(field),
                        format!("a {kind} boundary has no {field}: remove it"),
                    )),
                    _ => Ok(()),
                }
            };
            needs("value", b.value.is_some(), b.kind)?;
            needs("pressure_kind", b.pressure_kind.is_some(), b.kind)?;
            needs("traction", b.traction.is_some(), b.kind)?;
            if let Some(v) = b.value
                && !v.is_finite()
            {
                return Err(invalid(&at("value"), "a finite pressure (MPa)"));
            }
            if let Some(t) = b.traction
                && !(t[0].is_finite() && t[1].is_finite())
            {
                return Err(invalid(&at("traction"), "a finite [t_r, t_z] (MPa)"));
            }
        }
        Ok(())
    }

    /// The `[load]` rules both models share: the load that is the path parameter is
    /// followed from 0, so it has no value of its own; a pressure kind or surface needs a
    /// pressure to act on. (A load held at a non-zero value while another parameter is
    /// followed is applied first, by each model's preload path.)
    fn validate_loads(&self) -> Result<(), CaseError> {
        let l = &self.load;
        for (key, value, parameter) in [
            ("load.pressure", l.pressure, LoadParameter::Pressure),
            ("load.edge_moment", l.edge_moment, LoadParameter::EdgeMoment),
        ] {
            if value != 0.0 && l.parameter == parameter {
                return Err(invalid(
                    key,
                    format!(
                        "{} is given, but {key} is the path parameter (load.parameter = \"{parameter}\"), followed from 0; remove {key}",
                        short(value)
                    ),
                ));
            }
        }
        let pressure_acts = l.parameter == LoadParameter::Pressure || l.pressure != 0.0;
        for (key, set) in [
            (
                "load.pressure_kind",
                (l.pressure_kind != PressureKind::default()).then(|| l.pressure_kind.to_string()),
            ),
            (
                "load.surface",
                (l.surface != LoadSurface::default()).then(|| l.surface.to_string()),
            ),
        ] {
            if let Some(value) = set.filter(|_| !pressure_acts) {
                return Err(invalid(
                    key,
                    format!(
                        "\"{value}\": no pressure acts on this case (load.parameter = \"{}\", load.pressure = 0), so it would be ignored; remove it, hold a pressure or set load.parameter = \"pressure\"",
                        l.parameter
                    ),
                ));
            }
        }
        Ok(())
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
        assert_eq!(Case::from_table(c.to_table(), "table").unwrap(), c);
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
            ("[cap]\nh = \"thin\"", "cap.h"),
            ("[load]\nparameter = \"heat\"", "load.parameter"),
        ];
        for (text, field) in cases {
            let e = Case::from_toml(text, "t").unwrap_err().to_string();
            assert!(e.starts_with(field), "{text}: {e}");
        }
        let e = Case::from_toml("[active]\nconfig = \"rim\"", "t.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("\"edge\", \"bulk\" or \"full\"") && e.contains("t.toml line 2"),
            "{e}"
        );
        let e = Case::from_toml("[cap]\nradius = 3.0", "t")
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown field") && e.contains("radius"), "{e}");
        let e = Case::from_toml("[cap\nR = 3", "t").unwrap_err().to_string();
        assert!(e.contains("not valid"), "{e}");
    }

    #[test]
    fn overrides_take_the_sweep_path() {
        let c = Case::default();
        let o = c
            .with_overrides(&[
                ("cap.h".into(), parse_value("0.5")),
                ("active.config".into(), parse_value("edge")),
                ("active.theta_a".into(), parse_value("0.3")),
                ("active.fraction".into(), parse_value("0.5")),
            ])
            .unwrap();
        assert_eq!(o.cap.h, 0.5);
        assert_eq!(o.active.config, ActiveConfig::Edge);
        assert_eq!((o.active.theta_a, o.active.fraction), (None, Some(0.5)));
        let e = c
            .with_overrides(&[("cap.thickness".into(), parse_value("1"))])
            .unwrap_err()
            .to_string();
        assert!(e.contains("thickness"), "{e}");
        let e = c
            .with_overrides(&[("material.nu".into(), parse_value("0.7"))])
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("material.nu"), "{e}");
        assert!(c.with_overrides(&[("h".into(), parse_value("1"))]).is_err());
    }

    #[test]
    fn choices_serialise_as_their_names() {
        for (name, v) in Support::NAMES {
            assert_eq!(v.name(), *name);
            assert_eq!(Support::from_name(name), Some(*v));
        }
        assert_eq!(
            LoadParameter::allowed(),
            "\"kappa\", \"pressure\" or \"edge_moment\""
        );
    }
}
