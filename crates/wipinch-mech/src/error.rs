//! The mechanics crate's error type, and the out-of-range error every wipinch crate shares.

/// A number outside its allowed range: the one shape every wipinch crate reports it in.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field} = {} is not allowed: it must be {allowed}", compact(*.value))]
pub struct OutOfRange {
    /// The field (TOML key, flag or parameter name, with its context).
    pub field: String,
    /// The value given.
    pub value: f64,
    /// What is allowed, in words.
    pub allowed: String,
}

/// `v` as written, or in exponent form where that is shorter than hundreds of digits (1e300,
/// a subnormal).
fn compact(v: f64) -> String {
    let a = v.abs();
    if a.is_finite() && a != 0.0 && !(1e-4..1e9).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

impl OutOfRange {
    /// `field` = `value` is not allowed; `allowed` says what is.
    pub fn new(field: impl Into<String>, value: f64, allowed: impl Into<String>) -> Self {
        Self { field: field.into(), value, allowed: allowed.into() }
    }
}

/// The character of `name` that a terminal would act on instead of print (a control character
/// such as ESC, CR, LF or NUL, or a bidirectional override such as U+202E), if any.
pub fn unprintable(name: &str) -> Option<char> {
    let bidi = |c: char| matches!(c, '\u{200e}' | '\u{200f}' | '\u{061c}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}');
    name.chars().find(|&c| c.is_control() || bidi(c))
}

/// Everything that can go wrong in `wipinch-mech`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A numeric field is outside its allowed range.
    #[error(transparent)]
    OutOfRange(#[from] OutOfRange),
    /// No fabric of this name in the catalogue.
    #[error("unknown fabric `{name}`{}; known fabrics: {}", did_you_mean(.suggestions), .known.join(", "))]
    UnknownFabric {
        /// The name asked for.
        name: String,
        /// The nearest catalogue names.
        suggestions: Vec<String>,
        /// Every catalogue name.
        known: Vec<String>,
    },
    /// A fabric TOML file could not be parsed (syntax, missing or unknown key, wrong type).
    #[error("invalid fabric TOML{}: {message}", .origin.as_deref().map(|o| format!(" in {o}")).unwrap_or_default())]
    FabricToml {
        /// Where the text came from (a path), if known.
        origin: Option<String>,
        /// The parser's message (names the key and the line).
        message: String,
    },
    /// Two catalogue entries share a name.
    #[error("fabric name `{name}` appears twice")]
    DuplicateFabric {
        /// The repeated name.
        name: String,
    },
    /// A motion recording (CSV, JSON or simulator run file) is malformed.
    #[error("invalid recording{}: {location} {problem}", .origin.as_deref().map(|o| format!(" in {o}")).unwrap_or_default())]
    Recording {
        /// Where the text came from (a path), if known.
        origin: Option<String>,
        /// The row/column, key or sample that is wrong.
        location: String,
        /// What is wrong with it and what is allowed.
        problem: String,
    },
    /// Eq. 4 (wiping slide vs wiping deformation) needs at least two tracked object points.
    #[error(
        "the recording tracks {fingers} finger(s) and {extra} extra object point(s): telling wiping \
         slide from wiping deformation (Eqs. 4-5) compares distances between object points, so at \
         least two are needed (a second finger or an extra object point)"
    )]
    TooFewObjectPoints {
        /// Fingers in the recording (each brings its object point).
        fingers: usize,
        /// Extra object points.
        extra: usize,
    },
}

fn did_you_mean(s: &[String]) -> String {
    if s.is_empty() { String::new() } else { format!(" (did you mean {}?)", s.join(" or ")) }
}
