//! Field series: states of a run sampled for output as model-free data. A model samples
//! its states into [`FieldFrame`]s (points in the meridian plane, cells, named arrays);
//! output writes them (VTU, .pvd) and draws what follows from them alone (the revolved
//! surface, a bifurcation mode around the axis) with no model in hand. A frame written as
//! VTU reads back into the same frame (`output::vtk::read_frame`), so a run's surfaces can
//! be redrawn from its written meridians.

/// Where a sampled state lies on its path: `kappa` (1/mm; 0 on a load path), `parameter`
/// (the path parameter: kappa in 1/mm, eps, p in MPa or M in N mm/mm) and `arclength` (the
/// path's s; NaN for a state between path points, such as a located bifurcation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StateTag {
    pub kappa: f64,
    pub parameter: f64,
    pub arclength: f64,
}

impl StateTag {
    /// The stress-free start.
    pub const START: StateTag = StateTag {
        kappa: 0.0,
        parameter: 0.0,
        arclength: 0.0,
    };
}

/// The cells of a frame, in VTK's node order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CellShape {
    /// A polyline through all its points (the shell's meridian).
    PolyLine,
    /// A 9-node biquadratic quadrilateral (corners, midsides, centre).
    Quad9,
    /// A 6-node quadratic triangle (corners, midsides).
    Tri6,
    /// Linear cells, as a revolved frame has them.
    Quad4,
    Hexahedron,
    Wedge,
}

/// A named point or cell array: `components` (1 for a scalar, 3 for a vector in the
/// frame's x, y, z) values per point or cell, in the unit its name promises.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldArray {
    pub name: String,
    pub components: usize,
    pub values: Vec<f64>,
}

impl FieldArray {
    /// A scalar array.
    pub fn scalar(name: &str, values: Vec<f64>) -> Self {
        FieldArray {
            name: name.into(),
            components: 1,
            values,
        }
    }

    /// A vector array of 3-vectors.
    pub fn vector(name: &str, values: Vec<[f64; 3]>) -> Self {
        FieldArray {
            name: name.into(),
            components: 3,
            values: values.into_iter().flatten().collect(),
        }
    }
}

/// The array of a frame's harmonic mode, written as the (a, b, c) amplitudes of the
/// displacement a cos(n t) e_r + b sin(n t) e_t + c cos(n t) e_z at each point of the
/// meridian plane; revolving the frame turns them into the 3D mode.
pub const MODE_AMPLITUDES: &str = "mode";

/// One sampled state: points (mm) in the meridian plane x = r, y = 0, z, its cells, its
/// point and cell arrays, and its place on the path. `harmonic` is the mode number n when
/// the frame carries a bifurcation mode ([`MODE_AMPLITUDES`]).
#[derive(Clone, Debug, PartialEq)]
pub struct FieldFrame {
    pub tag: StateTag,
    /// Midsurface radius R of the cap (mm), for kappa R.
    pub radius: f64,
    pub points: Vec<[f64; 3]>,
    pub cells: Vec<(CellShape, Vec<usize>)>,
    pub point_data: Vec<FieldArray>,
    pub cell_data: Vec<FieldArray>,
    pub harmonic: Option<usize>,
}

impl FieldFrame {
    /// The frame's field data: kappa (1/mm), kappa_R, parameter, arclength, R (mm).
    pub fn field(&self) -> [(&'static str, f64); 5] {
        let t = &self.tag;
        [
            ("kappa", t.kappa),
            ("kappa_R", t.kappa * self.radius),
            ("parameter", t.parameter),
            ("arclength", t.arclength),
            ("radius", self.radius),
        ]
    }

    /// The point array named `name`, if the frame has it.
    pub fn point_array(&self, name: &str) -> Option<&FieldArray> {
        self.point_data.iter().find(|a| a.name == name)
    }
}

/// A path's sampled states for output: the stress-free reference, the first fold (if
/// any) and every path point in order. A point lies before the first fold while its
/// arclength is below the fold's.
#[derive(Clone, Debug)]
pub struct PathFields {
    pub reference: FieldFrame,
    pub fold: Option<FieldFrame>,
    pub points: Vec<FieldFrame>,
}
