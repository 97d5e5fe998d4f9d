//! The element interface and the registry that element crates fill through `inventory`.
//!
//! An element type registers a builder under its card name:
//!
//! ```ignore
//! wingdiv_core::register_element! {
//!     wingdiv_core::ElementType {
//!         card: "CROD",
//!         properties: &["PROD"],
//!         summary: "axial and torsion rod",
//!         build: build_crod,
//!     }
//! }
//! ```
//! The builder reads its own card and property fields, so any registered card flows from the
//! bulk data reader to assembly with no central list.

use crate::card::Card;
use crate::coord::Frame;
use crate::error::ErrorClass;
use crate::error::ModelError;
use crate::ids::{CoordId, ElementId, MaterialId, NodeId, PropertyId};
use crate::material::Material;
use crate::model::{Geometry, Model};
use nalgebra::{DMatrix, Vector3};
use std::collections::BTreeMap;
use std::sync::OnceLock;

/// The frame in which an element gives its matrices.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MatrixFrame {
    /// Basic coordinates at every node (structural elements).
    Basic,
    /// Each node's displacement frame CD (Nastran scalar elements: CELAS, CMASS, GENEL).
    NodalGlobal,
}

/// How mass is distributed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MassKind {
    /// Lumped (diagonal translational mass).
    #[default]
    Lumped,
    /// Consistent, where the element has one (lumped otherwise).
    Consistent,
}

impl MassKind {
    /// The mass a model's `PARAM,COUPMASS` asks for, as Nastran reads it: a value > 0 selects
    /// coupled (consistent) mass; blank, 0 or negative (the default, -1) lumped.
    pub fn from_params(params: &BTreeMap<String, crate::card::Field>) -> MassKind {
        match params.get("COUPMASS") {
            Some(crate::card::Field::Int(v)) if *v > 0 => MassKind::Consistent,
            Some(crate::card::Field::Real(v)) if *v > 0.0 => MassKind::Consistent,
            _ => MassKind::Lumped,
        }
    }
}

/// The weights of the exact derivative at `phi_0` of a trigonometric polynomial with
/// harmonics 0, 2 and 4 (period pi) from its values at `phi_0 + j pi/5`, j = 0..5 (per
/// radian): `W_j = (2/5) (2 sin(2 pi j/5) + 4 sin(4 pi j/5))`. A lamina's rotated stiffness is
/// such a polynomial in its angle, so the builds of an element at those angles, weighted so,
/// are the `others` of [`Element::material_derivative`] for a derivative in its material angle.
pub fn angle_derivative_weights() -> [f64; 5] {
    let mut w = [0.0; 5];
    for (j, wj) in w.iter_mut().enumerate() {
        let t = 2.0 * std::f64::consts::PI * j as f64 / 5.0;
        *wj = 0.4 * (2.0 * t.sin() + 4.0 * (2.0 * t).sin());
    }
    w
}

/// A built element: its nodes and its matrices.
///
/// Matrices are `6n x 6n` for the `n` nodes of [`Element::nodes`], node-major with the DOFs in
/// the order Ux Uy Uz Rx Ry Rz, in the frame of [`Element::frame`]. The caller owns the
/// buffers: they arrive zeroed and of the right size.
pub trait Element: Send + Sync + std::fmt::Debug {
    /// The element id.
    fn id(&self) -> ElementId;
    /// The card name it was built from.
    fn card(&self) -> &'static str;
    /// Its nodes, in matrix order (repeated nodes are not allowed).
    fn nodes(&self) -> &[NodeId];
    /// The frame of its matrices.
    fn frame(&self) -> MatrixFrame {
        MatrixFrame::Basic
    }
    /// Whether it has stiffness (concentrated masses do not).
    fn has_stiffness(&self) -> bool {
        true
    }
    /// Add the stiffness into `k` (`6n x 6n`, zeroed).
    fn stiffness(&self, k: &mut DMatrix<f64>);
    /// Whether the stiffness is a linear function of the element's material matrices (no
    /// condensed internal modes, no stiffness taken from a material-dependent ratio): then its
    /// derivative in a material angle is exact from a few builds at other angles (the
    /// divergence sensitivities). `false` unless the element type says so.
    fn stiffness_linear_in_material(&self) -> bool {
        false
    }
    /// The derivative of the stiffness along a change of the element's material, given as
    /// weights `w_j` on the same element built with other materials (`others`): for a
    /// stiffness linear in its material that is `sum_j w_j K_j`; an element whose stiffness is
    /// not linear (condensed internal modes) differentiates through its own construction
    /// (CQUAD4: the Schur complement's derivative). Adds it into `k` (`6n x 6n`, zeroed, the
    /// frame of [`Element::stiffness`]); `false` if the element cannot.
    fn material_derivative(&self, others: &[(f64, &dyn Element)], k: &mut DMatrix<f64>) -> bool {
        if !self.stiffness_linear_in_material() {
            return false;
        }
        let n = k.nrows();
        let mut buf = DMatrix::zeros(n, n);
        for (w, e) in others {
            if e.nodes().len() != self.nodes().len() {
                return false;
            }
            buf.fill(0.0);
            e.stiffness(&mut buf);
            *k += &buf * *w;
        }
        true
    }
    /// The element as `Any` (for [`Element::material_derivative`] of one element type on
    /// others of its type); `None` unless the type says so.
    fn as_any(&self) -> Option<&dyn std::any::Any> {
        None
    }
    /// Add the mass into `m` (`6n x 6n`, zeroed); `false` if the element has no mass.
    /// Structural mass is per unit of the model's mass unit before WTMASS scaling.
    fn mass(&self, kind: MassKind, m: &mut DMatrix<f64>) -> bool {
        let _ = (kind, m);
        false
    }
    /// Notes for the user about the element's input that are not errors (each a full
    /// sentence naming the card and its id); the deck reader lists them with its warnings.
    fn warnings(&self) -> Vec<String> {
        Vec::new()
    }
}

/// What an element builder may look up: node positions, frames, properties, materials.
pub struct BuildContext<'a> {
    /// The model being built.
    pub model: &'a Model,
    /// Its resolved geometry.
    pub geometry: &'a Geometry,
}

impl<'a> BuildContext<'a> {
    /// The basic position of a node the card refers to.
    pub fn position(&self, card: &Card, node: NodeId) -> Result<Vector3<f64>, ModelError> {
        self.geometry.position(node).ok_or_else(|| {
            card.error(
                ErrorClass::Reference,
                format!("refers to {node}, which is not defined; add its GRID card"),
            )
        })
    }

    /// The property a card refers to, checking it is one of the `expected` card names.
    pub fn property(&self, card: &Card, pid: PropertyId, expected: &[&str]) -> Result<&'a Card, ModelError> {
        let p = self.model.properties.get(&pid).ok_or_else(|| {
            card.error(
                ErrorClass::Reference,
                format!(
                    "refers to {pid}, which is not defined; add a {} card",
                    expected.join(" or ")
                ),
            )
        })?;
        if !expected.contains(&p.name.as_str()) {
            return Err(card.error(
                ErrorClass::Range,
                format!(
                    "refers to {pid}, a {} card, but a {} is expected",
                    p.name,
                    expected.join(" or ")
                ),
            ));
        }
        Ok(p)
    }

    /// The material a card refers to.
    pub fn material(&self, card: &Card, mid: MaterialId) -> Result<&'a Material, ModelError> {
        self.model.materials.get(&mid).map(|(m, _)| m).ok_or_else(|| {
            card.error(
                ErrorClass::Reference,
                format!("refers to {mid}, which is not defined; add a MAT1, MAT2 or MAT8 card"),
            )
        })
    }

    /// A resolved coordinate frame a card refers to.
    pub fn frame(&self, card: &Card, cid: CoordId) -> Result<Frame, ModelError> {
        self.geometry.frame(cid).ok_or_else(|| {
            card.error(
                ErrorClass::Reference,
                format!("refers to {cid}, which is not defined; add a CORD2R card"),
            )
        })
    }

    /// The displacement frame (CD) of a node, as basic_from_cd.
    pub fn node_frame(&self, card: &Card, node: NodeId) -> Result<Frame, ModelError> {
        self.geometry.displacement_frame(node).ok_or_else(|| {
            card.error(
                ErrorClass::Reference,
                format!("refers to {node}, which is not defined; add its GRID card"),
            )
        })
    }
}

/// The builder an element type registers: reads its card (and property, material) and
/// returns the built element or an error naming the card.
pub type ElementBuilder = fn(&Card, &BuildContext<'_>) -> Result<Box<dyn Element>, ModelError>;

/// A registered element type.
pub struct ElementType {
    /// Card name (`CQUAD4`).
    pub card: &'static str,
    /// Property card names it accepts (`PSHELL`, `PCOMP`); empty if it needs none.
    pub properties: &'static [&'static str],
    /// One line on what it is and its formulation.
    pub summary: &'static str,
    /// Builds the element from its card.
    pub build: ElementBuilder,
}

inventory::collect!(ElementType);

/// Register an element type (usable from crates that do not depend on `inventory`).
#[macro_export]
macro_rules! register_element {
    ($e:expr) => {
        $crate::inventory::submit! { $e }
    };
}

struct ElementRegistry {
    by_card: BTreeMap<&'static str, &'static ElementType>,
    property_cards: BTreeMap<&'static str, Vec<&'static str>>,
}

fn registry() -> Result<&'static ElementRegistry, String> {
    static REG: OnceLock<Result<ElementRegistry, String>> = OnceLock::new();
    REG.get_or_init(|| {
        let mut by_card = BTreeMap::new();
        let mut property_cards: BTreeMap<&'static str, Vec<&'static str>> = BTreeMap::new();
        for t in inventory::iter::<ElementType> {
            if by_card.insert(t.card, t).is_some() {
                return Err(format!("element card {} is registered twice", t.card));
            }
            for p in t.properties {
                property_cards.entry(*p).or_default().push(t.card);
            }
        }
        Ok(ElementRegistry {
            by_card,
            property_cards,
        })
    })
    .as_ref()
    .map_err(Clone::clone)
}

/// Registry lookups.
pub mod registry {
    use super::*;

    /// The element type for a card name.
    pub fn element_type(card: &str) -> Option<&'static ElementType> {
        registry().ok()?.by_card.get(card).copied()
    }

    /// The element type for a card name, or a message naming the card and listing every
    /// registered one.
    pub fn require(card: &str) -> Result<&'static ElementType, String> {
        element_type(card).ok_or_else(|| {
            format!(
                "unknown element card {card}; known element cards: {}",
                element_cards().join(", ")
            )
        })
    }

    /// All registered element types, sorted by card name. An error if a card is registered
    /// twice (a build mistake, named in the message).
    pub fn element_types() -> Result<Vec<&'static ElementType>, String> {
        Ok(registry()?.by_card.values().copied().collect())
    }

    /// Sorted element card names.
    pub fn element_cards() -> Vec<&'static str> {
        registry()
            .map(|r| r.by_card.keys().copied().collect())
            .unwrap_or_default()
    }

    /// Whether a card name is a property card some registered element accepts.
    pub fn is_property_card(card: &str) -> bool {
        registry().map(|r| r.property_cards.contains_key(card)).unwrap_or(false)
    }

    /// Check the registry is consistent (no duplicate card).
    pub fn check() -> Result<(), String> {
        registry().map(|_| ())
    }
}
