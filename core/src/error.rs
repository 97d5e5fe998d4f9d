//! Errors of model building and of the structural solution.

use crate::dof::Dof;
use crate::ids::NodeId;
use crate::source::Source;

/// A problem with the model as given: each names the entity and where it came from.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// A card's field is missing, of the wrong type or out of range, or the card refers to
    /// something that does not exist. Fix the named field of the named card.
    #[error("{source_loc}: {card}{}: {message}", id.map(|i| format!(" {i}")).unwrap_or_default())]
    Card {
        /// Where the card is.
        source_loc: Source,
        /// Card name.
        card: String,
        /// Its id (field 1) when it has one.
        id: Option<i64>,
        /// What is wrong and what is expected.
        message: String,
    },
    /// No element type is registered for this card name.
    #[error("{source_loc}: unknown element card {card}; known element cards: {}", known.join(", "))]
    UnknownElement {
        /// Where the card is.
        source_loc: Source,
        /// The card name given.
        card: String,
        /// Sorted names of the registered element cards.
        known: Vec<&'static str>,
    },
    /// Two entities of one kind share an id.
    #[error("{source_loc}: duplicate {kind} id {id} (first defined at {first})")]
    Duplicate {
        /// Where the second definition is.
        source_loc: Source,
        /// Entity kind (`GRID`, `element`, `property`, ...).
        kind: &'static str,
        /// The id.
        id: u32,
        /// Where the first definition is.
        first: Source,
    },
    /// Several problems, all reported together.
    #[error("{} problems in the model:\n{}", .0.len(), .0.iter().map(|e| format!("  {e}")).collect::<Vec<_>>().join("\n"))]
    Many(Vec<ModelError>),
}

impl ModelError {
    /// Combine a list of errors into one (none gives `Ok`).
    pub fn collect(mut errors: Vec<ModelError>) -> Result<(), ModelError> {
        match errors.len() {
            0 => Ok(()),
            1 => Err(errors.remove(0)),
            _ => Err(ModelError::Many(errors)),
        }
    }
}

/// A DOF named in a solver message.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DofRef {
    /// The node.
    pub node: NodeId,
    /// The component.
    pub dof: Dof,
}

impl std::fmt::Display for DofRef {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} {}", self.node, self.dof)
    }
}

fn list(dofs: &[(DofRef, f64)]) -> String {
    dofs.iter()
        .map(|(d, v)| format!("{d} ({v:.3e})"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A failure of the structural solution.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// The model is wrong before any solve.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The stiffness is singular: the structure has a mechanism (a rigid-body motion that no
    /// constraint holds, or a part with nothing attached). The DOFs whose pivots collapsed are
    /// listed with the ratio of their diagonal stiffness to their pivot; constrain them, or
    /// connect the parts they belong to.
    #[error("the stiffness matrix is singular (a mechanism) at {}; add constraints (SPC) or connect these DOFs", list(.dofs))]
    Mechanism {
        /// DOFs with their pivot ratio (diagonal over pivot).
        dofs: Vec<(DofRef, f64)>,
    },
    /// The stiffness has negative pivots: the matrix is not positive definite (a material or
    /// property with negative stiffness, or a stiffness shifted past an eigenvalue).
    #[error("the stiffness matrix is not positive definite: negative pivots at {}; check the materials and properties of the elements at these DOFs", list(.dofs))]
    Indefinite {
        /// DOFs with their (negative) pivots.
        dofs: Vec<(DofRef, f64)>,
    },
    /// A request names a DOF that the constraints remove or that does not exist.
    #[error("{0}")]
    Request(String),
    /// The eigen solution did not converge.
    #[error("eigen solution did not converge: {0}")]
    Eigen(String),
    /// Memory could not be had for the factorisation.
    #[error("out of memory while factoring a {n} x {n} stiffness matrix")]
    OutOfMemory {
        /// Matrix order.
        n: usize,
    },
    /// A solution would need more memory than is available: the estimate and the budget
    /// ([`crate::memory`]).
    #[error(transparent)]
    Memory(#[from] crate::memory::MemoryError),
}

/// A stable, machine-readable class of an input error, for tests and tools that must tell
/// errors apart without matching their wording. Every reader's error type has a `class()`
/// ([`ModelError::class`], [`crate::bulk::ReadError::class`], [`SolveError::class`], and in
/// `wingdiv_aero` `AeroError::class`, `NastranError::class`, `StudyError::class`); the
/// message itself stays the human contract (file, line, card, id, what to fix).
///
/// | class | meaning |
/// | --- | --- |
/// | `syntax` | the text does not form cards or TOML: no BEGIN BULK, no ENDDATA (truncated), a bad card name, a stray continuation, a THRU without a start, bad TOML |
/// | `type` | a field or key of the wrong kind, or a required one left blank |
/// | `number` | a number that does not parse or is not finite: NaN, inf, exponent or integer overflow |
/// | `range` | a value outside what is allowed: ids 0, negative or above 99,999,999, components, backward ranges, names not in the allowed list |
/// | `duplicate` | two entities of one kind share an id |
/// | `reference` | a reference to something not defined (grid, property, material, frame, set, model name) |
/// | `include` | an INCLUDE that cannot be read or that forms a cycle |
/// | `encoding` | bytes that are not UTF-8 text |
/// | `io` | a file that cannot be read |
/// | `resource` | a request beyond a limit: over-long lines, THRU or case counts, box counts |
/// | `unknown-card` | cards wingdiv does not know, under `--strict` |
/// | `geometry` | degenerate structural geometry: coincident nodes, collapsed, bow-tie, concave or collinear elements, degenerate frames |
/// | `material` | non-physical materials and properties: zero or negative moduli, thickness, area |
/// | `singular` | a stiffness that is singular or not positive definite (a singular laminate, a mechanism) |
/// | `aero-geometry` | degenerate aerodynamic boxes: zero span or chord, bad divisions, a control point on a vortex line |
/// | `spline` | a spline that cannot be built: no structural points in reach, too few or collinear points, boxes outside its panel |
/// | `unknown-key` | a key a study, surface or settings table does not have |
/// | `missing` | a required table or key is absent |
/// | `usage` | command-line arguments that cannot be used |
/// | `other` | anything else |
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ErrorClass {
    /// Text that does not form cards or TOML.
    Syntax,
    /// A field or key of the wrong kind, or a required one blank.
    Type,
    /// A number that does not parse or is not finite.
    Number,
    /// A value outside what is allowed.
    Range,
    /// Two entities of one kind share an id.
    Duplicate,
    /// A reference to something not defined.
    Reference,
    /// An INCLUDE that cannot be read or forms a cycle.
    Include,
    /// Bytes that are not UTF-8 text.
    Encoding,
    /// A file that cannot be read.
    Io,
    /// A request beyond a limit.
    Resource,
    /// Unknown cards under `--strict`.
    UnknownCard,
    /// Degenerate structural geometry.
    Geometry,
    /// Non-physical materials and properties.
    Material,
    /// A singular or indefinite stiffness.
    Singular,
    /// Degenerate aerodynamic boxes.
    AeroGeometry,
    /// A spline that cannot be built.
    Spline,
    /// A key that a table does not have.
    UnknownKey,
    /// A required table or key is absent.
    Missing,
    /// Command-line arguments that cannot be used.
    Usage,
    /// Anything else.
    Other,
}

impl ErrorClass {
    /// The class name used in manifests and tests (`aero-geometry`, ...).
    pub fn as_str(self) -> &'static str {
        match self {
            ErrorClass::Syntax => "syntax",
            ErrorClass::Type => "type",
            ErrorClass::Number => "number",
            ErrorClass::Range => "range",
            ErrorClass::Duplicate => "duplicate",
            ErrorClass::Reference => "reference",
            ErrorClass::Include => "include",
            ErrorClass::Encoding => "encoding",
            ErrorClass::Io => "io",
            ErrorClass::Resource => "resource",
            ErrorClass::UnknownCard => "unknown-card",
            ErrorClass::Geometry => "geometry",
            ErrorClass::Material => "material",
            ErrorClass::Singular => "singular",
            ErrorClass::AeroGeometry => "aero-geometry",
            ErrorClass::Spline => "spline",
            ErrorClass::UnknownKey => "unknown-key",
            ErrorClass::Missing => "missing",
            ErrorClass::Usage => "usage",
            ErrorClass::Other => "other",
        }
    }

    /// The class of a card's error from the card name and its message. The rules are fixed
    /// and checked by the malformed-input corpus (`tests/data/malformed`): the kind of
    /// problem first (type, number, resource, reference, range), then the card family
    /// (splines, aerodynamic panels), then the physical kind (singular, material, geometry).
    pub fn of_card_message(card: &str, message: &str) -> ErrorClass {
        let m = message.to_ascii_lowercase();
        let has = |keys: &[&str]| keys.iter().any(|k| m.contains(k));
        if has(&[
            "not a finite",
            "overflows",
            "not a valid real",
            "not a number",
            "neither a number",
            "out of range (|n|",
        ]) {
            return ErrorClass::Number;
        }
        if has(&[
            "is blank, expected",
            "expected an integer",
            "expected a real",
            "expected a character",
        ]) {
            return ErrorClass::Type;
        }
        if has(&["the limit is", "too many", "memory"]) {
            return ErrorClass::Resource;
        }
        if has(&["not allowed with --strict"]) {
            return ErrorClass::UnknownCard;
        }
        if has(&["needs a start id"]) {
            return ErrorClass::Syntax;
        }
        if has(&[
            "positive id",
            "expected components",
            "runs backwards",
            "is not one of 1..6",
        ]) {
            return ErrorClass::Range;
        }
        let spline = card.starts_with("SPLINE") || card == "SET1";
        if !spline
            && has(&[
                "not defined",
                "does not exist",
                "is circular",
                "selects no",
                "has no ",
                "no such",
            ])
            && !has(&["has no plies"])
        {
            return ErrorClass::Reference;
        }
        if spline {
            return ErrorClass::Spline;
        }
        if card.starts_with("CAERO") || card.starts_with("PAERO") || card == "AEFACT" {
            return ErrorClass::AeroGeometry;
        }
        if has(&["not positive definite", "singular"]) {
            return ErrorClass::Singular;
        }
        if has(&[
            "convex",
            "collinear",
            "coincide",
            "zero length",
            "zero area",
            "area is zero",
            "diagonals",
            "degenerate",
            "parallel",
            "twice",
            "warp",
            "points a and b",
            "on one line",
        ]) {
            return ErrorClass::Geometry;
        }
        if card.starts_with("MAT")
            || card.starts_with('P')
            || has(&[
                "thickness",
                "modulus",
                "physical",
                "area",
                "positive",
                "plies",
                "poisson",
            ])
        {
            return ErrorClass::Material;
        }
        if has(&["expected", "must be"]) {
            return ErrorClass::Range;
        }
        ErrorClass::Other
    }
}

impl std::fmt::Display for ErrorClass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl ModelError {
    /// The class of this error (of its first problem for [`ModelError::Many`]).
    pub fn class(&self) -> ErrorClass {
        match self {
            ModelError::Card { card, message, .. } => ErrorClass::of_card_message(card, message),
            ModelError::UnknownElement { .. } => ErrorClass::Reference,
            ModelError::Duplicate { .. } => ErrorClass::Duplicate,
            ModelError::Many(v) => v.first().map_or(ErrorClass::Other, ModelError::class),
        }
    }

    /// The classes of every problem, in order.
    pub fn classes(&self) -> Vec<ErrorClass> {
        match self {
            ModelError::Many(v) => v.iter().flat_map(ModelError::classes).collect(),
            e => vec![e.class()],
        }
    }
}

impl SolveError {
    /// The class of this error: the model's for [`SolveError::Model`], `singular` for a
    /// mechanism or an indefinite stiffness, `resource` for memory.
    pub fn class(&self) -> ErrorClass {
        match self {
            SolveError::Model(e) => e.class(),
            SolveError::Mechanism { .. } | SolveError::Indefinite { .. } => ErrorClass::Singular,
            SolveError::Request(_) => ErrorClass::Reference,
            SolveError::Eigen(_) => ErrorClass::Other,
            SolveError::OutOfMemory { .. } | SolveError::Memory(_) => ErrorClass::Resource,
            #[allow(unreachable_patterns)]
            _ => ErrorClass::Other,
        }
    }
}
