//! Errors of the aerodynamic layer.

/// Something an aerodynamic model cannot do with the given lattice or flow.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AeroError {
    /// The lattice or a box is degenerate (zero span, zero chord, ...): names the box.
    #[error("aero box {box_id}: {message}")]
    Geometry {
        /// The box id.
        box_id: u32,
        /// What is wrong and what to change.
        message: String,
    },
    /// A formula is singular for a pair of boxes (the thesis lattice's aligned points).
    #[error(
        "{model}: the influence of box {source_box} on the control point of box {target_box} is singular: {message}"
    )]
    Singular {
        /// The model.
        model: &'static str,
        /// The box whose control point is affected.
        target_box: u32,
        /// The box whose vortex induces.
        source_box: u32,
        /// Why, and how to avoid it.
        message: String,
    },
    /// The flow is outside the model's range (e.g. Mach >= 1).
    #[error("{0}")]
    Flow(String),
    /// The model cannot do what is asked (e.g. images for strip theory).
    #[error("{0}")]
    Unsupported(String),
    /// The influence matrix is singular or ill-conditioned.
    #[error(
        "the aerodynamic influence matrix is singular or ill-conditioned (condition estimate {condition:.3e}); boxes involved: {boxes:?}"
    )]
    IllConditioned {
        /// Condition estimate.
        condition: f64,
        /// Boxes most involved.
        boxes: Vec<u32>,
    },
    /// Settings that do not parse: names the setting.
    #[error("settings of {model}: {message}")]
    Settings {
        /// The model.
        model: String,
        /// What is wrong and what is expected.
        message: String,
    },
    /// No model of this name is registered.
    #[error("unknown aero model '{name}'; known models: {}", known.join(", "))]
    UnknownModel {
        /// Name asked for.
        name: String,
        /// Registered names, sorted.
        known: Vec<&'static str>,
    },
    /// The matrices would need more memory than is available (the estimate and the budget).
    #[error(transparent)]
    Memory(#[from] wingdiv_core::memory::MemoryError),
}

use wingdiv_core::error::ErrorClass;

impl AeroError {
    /// The stable class of this error (see [`ErrorClass`]): degenerate boxes and a control
    /// point on a vortex line are `aero-geometry`; an ill-conditioned matrix is `singular`.
    pub fn class(&self) -> ErrorClass {
        match self {
            AeroError::Geometry { message, .. } => {
                if message.contains("the limit is") {
                    ErrorClass::Resource
                } else if message.contains("not finite") || message.contains("NaN") {
                    ErrorClass::Number
                } else if message.contains("must be a positive integer") {
                    ErrorClass::Range
                } else if message.contains("spline") || message.contains("no node") || message.contains("no skin") {
                    ErrorClass::Spline
                } else {
                    ErrorClass::AeroGeometry
                }
            }
            AeroError::Singular { .. } => ErrorClass::AeroGeometry,
            AeroError::IllConditioned { .. } => ErrorClass::Singular,
            AeroError::Flow(_) => ErrorClass::Range,
            AeroError::Unsupported(m) => {
                let l = m.to_ascii_lowercase();
                if ["spline", "set1", "grids", "skin", "covers no boxes"]
                    .iter()
                    .any(|k| l.contains(k))
                {
                    ErrorClass::Spline
                } else if l.contains("not defined") {
                    ErrorClass::Reference
                } else {
                    ErrorClass::Usage
                }
            }
            AeroError::Settings { message, .. } => toml_class(message),
            AeroError::UnknownModel { .. } => ErrorClass::Reference,
            AeroError::Memory(_) => ErrorClass::Resource,
        }
    }
}

/// The class of a TOML reading message (`line N: ...` from the toml crate or our checks).
pub fn toml_class(message: &str) -> ErrorClass {
    let m = message.to_ascii_lowercase();
    let has = |keys: &[&str]| keys.iter().any(|k| m.contains(k));
    if has(&[
        "unknown field",
        "unknown variant",
        "no such setting",
        "unknown key",
        "not a numeric parameter",
    ]) {
        ErrorClass::UnknownKey
    } else if has(&[
        "not valid utf-8",
        "did not contain valid utf-8",
        "invalid utf-8",
        "is not utf-8",
    ]) {
        ErrorClass::Encoding
    } else if has(&["cannot read", "no such file", "os error"]) {
        ErrorClass::Io
    } else if has(&[
        "missing field",
        "needs a",
        "no [[cases]]",
        "no [surface]",
        "no model source",
    ]) {
        ErrorClass::Missing
    } else if has(&["the limit is", "too many", "at most"]) {
        ErrorClass::Resource
    } else if has(&[
        "invalid type",
        " is the string",
        " is the boolean",
        " is the date",
        " is a table",
        "wrong type",
    ]) {
        ErrorClass::Type
    } else if has(&["no such aero model", "unknown aero model", "not defined", "refers to"])
        || (has(&["aero: '"]) && has(&["is not known"]))
    {
        ErrorClass::Reference
    } else if has(&["nan", "inf", "not finite"]) {
        ErrorClass::Number
    } else if has(&[
        "expected `",
        "unclosed",
        "invalid ",
        "duplicate key",
        "must be quoted",
        "recursion",
    ]) {
        ErrorClass::Syntax
    } else if has(&["expected", "must be", "must have", "is not known"]) {
        ErrorClass::Range
    } else {
        ErrorClass::Syntax
    }
}

impl crate::nastran::NastranError {
    /// The stable class of this error (see [`ErrorClass`]).
    pub fn class(&self) -> ErrorClass {
        use crate::nastran::NastranError;
        match self {
            NastranError::Model(e) => e.class(),
            NastranError::Solve { error, .. } => error.class(),
            NastranError::Aero(e) => e.class(),
            NastranError::Request(m) => {
                if m.contains("SPLINE") || m.contains("spline") {
                    ErrorClass::Spline
                } else if m.contains("selects no") || m.contains("no subcase has") || m.contains("has no") {
                    ErrorClass::Reference
                } else {
                    ErrorClass::Usage
                }
            }
        }
    }
}

impl crate::study::StudyError {
    /// The stable class of the first problem (see [`ErrorClass`]).
    pub fn class(&self) -> ErrorClass {
        self.messages.first().map_or(ErrorClass::Other, |m| toml_class(m))
    }
}
