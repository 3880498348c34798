//! Koiter's post-buckling record at the shell's first bifurcation (docs/MODEL.md §5b).

use serde::{Deserialize, Serialize};

/// Koiter's post-buckling analysis at the first bifurcation (the JSON key
/// `postbuckling`, docs/MODEL.md §5b).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Postbuckling {
    /// Koiter's b in lambda / lambda_b = 1 + b xi^2 + ..., xi the mode's amplitude over h
    /// (the mode normalised by its largest normal displacement); null where it is not
    /// defined or means nothing (the note says why).
    pub b: Option<f64>,
    /// b > 0: the bifurcated branch rises (the cap ovalises stably and can carry more).
    pub stable: Option<bool>,
    /// The bifurcation's harmonic.
    pub mode_n: usize,
    /// The path parameter at the bifurcation, in its units.
    pub value: f64,
    /// (lambda_fold - lambda_b) / lambda_b; null without a fold.
    pub fold_distance: Option<f64>,
    /// b's shares: the quartic term, the second-order field in harmonic 0 and in 2n
    /// (their sum is b where b is given).
    pub parts: Option<[f64; 3]>,
    /// For b < 0, Koiter's law: the snap value of a cap with an imperfection xi_bar h in
    /// the mode's shape, (1 - lambda_s/lambda_b)^(3/2) = (3 sqrt(3)/2) sqrt(-b) xi_bar.
    #[serde(default)]
    pub knockdown: Vec<Knockdown>,
    /// Why b is not given, when it is not.
    pub note: Option<String>,
}

/// One imperfection amplitude (over h) and the snap value it gives (path units).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Knockdown {
    pub xi_bar: f64,
    pub value: f64,
    /// Whether the knockdown 1 - value/lambda_b is smaller than the distance to the fold
    /// (and the value positive): the one-mode law's range. Beyond it the number is the
    /// law's, not the cap's.
    pub within_expansion: bool,
}
