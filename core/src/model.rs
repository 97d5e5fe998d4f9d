//! The structural model: nodes, coordinate systems, materials, properties, elements,
//! constraints and loads, and its resolved geometry.

use crate::card::{Card, Field};
use crate::coord::{Cord2R, Frame};
use crate::dof::{Dof, DofSet};
use crate::element::{BuildContext, Element, registry};
use crate::error::{ErrorClass, ModelError};
use crate::ids::{CoordId, ElementId, MaterialId, NodeId, PropertyId};
use crate::material::Material;
use crate::rigid::RigidElement;
use crate::source::Source;
use nalgebra::Vector3;
use std::collections::{BTreeMap, HashMap};
use std::sync::Arc;

/// A structural node (GRID).
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    /// Its id.
    pub id: NodeId,
    /// The system its coordinates are given in (CP).
    pub cp: CoordId,
    /// Coordinates in CP.
    pub x: [f64; 3],
    /// The system its displacements, loads and constraints are expressed in (CD).
    pub cd: CoordId,
    /// Permanent single-point constraints (PS).
    pub ps: DofSet,
    /// Where it was defined.
    pub source: Source,
}

/// A single-point constraint on some DOFs of a node, member of a constraint set.
#[derive(Debug, Clone, PartialEq)]
pub struct Spc {
    /// Set id (selected by `SPC =` in case control).
    pub set: u32,
    /// The node.
    pub node: NodeId,
    /// Constrained components, in the node's CD frame.
    pub dofs: DofSet,
    /// Enforced value (0 for a plain constraint).
    pub value: f64,
    /// Where it was defined.
    pub source: Source,
}

/// One term of a multipoint constraint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MpcTerm {
    /// The node.
    pub node: NodeId,
    /// The component (in the node's CD frame).
    pub dof: Dof,
    /// Coefficient.
    pub coef: f64,
}

/// A linear multipoint constraint `sum coef_i u_i = 0`; the first term is the dependent DOF,
/// which is eliminated exactly. MPC cards give them in sets selected by `MPC =`; rigid
/// elements give them always (see [`crate::rigid`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Mpc {
    /// Set id (selected by `MPC =`), or the rigid element's id.
    pub set: u32,
    /// The card it came from (`MPC`, `RBE2`, ...), for messages.
    pub card: String,
    /// Terms; `terms[0]` is dependent.
    pub terms: Vec<MpcTerm>,
    /// Where it was defined.
    pub source: Source,
}

/// A static load entry of a load set.
#[derive(Debug, Clone, PartialEq)]
pub enum Load {
    /// A force (FORCE) or moment (MOMENT) at a node, given in system `cid`.
    Nodal {
        /// The node.
        node: NodeId,
        /// System of the vector (0 = basic).
        cid: CoordId,
        /// True for a moment, false for a force.
        moment: bool,
        /// The vector, scale factor applied.
        vector: [f64; 3],
        /// Where it was defined.
        source: Source,
    },
    /// A combination of other load sets (LOAD): `scale * sum s_i * set_i`.
    Combination {
        /// Overall scale.
        scale: f64,
        /// (factor, set id) pairs.
        parts: Vec<(f64, u32)>,
        /// Where it was defined.
        source: Source,
    },
    /// An enforced displacement (SPCD) of components that the subcase's SPC set constrains:
    /// it replaces their SPC value in the subcases whose `LOAD =` selects this set directly
    /// (as in Nastran, a LOAD combination does not combine SPCD sets).
    Enforced {
        /// The node.
        node: NodeId,
        /// The components (in the node's CD frame).
        dofs: DofSet,
        /// The value.
        value: f64,
        /// The card.
        card: Card,
    },
    /// A gravity or acceleration field (GRAV): the load is `M a` with the model's mass matrix
    /// (lumped, or coupled under `PARAM COUPMASS`), WTMASS applied.
    Gravity {
        /// System of the vector.
        cid: CoordId,
        /// The acceleration `A N` (in CID).
        vector: [f64; 3],
        /// The card.
        card: Card,
    },
    /// A pressure on shell elements (PLOAD2, PLOAD4), distributed consistently with the
    /// element's shape functions.
    Pressure {
        /// The elements.
        elements: Vec<ElementId>,
        /// The pressure at the corners (G1..G4; equal for a uniform one).
        pressures: [f64; 4],
        /// The direction (CID, N) when it is not the element normal.
        direction: Option<(CoordId, [f64; 3])>,
        /// The card.
        card: Card,
    },
    /// A force or moment whose direction is given by grids (FORCE1, FORCE2, MOMENT1,
    /// MOMENT2): along `G1 -> G2`, or along `(G2 - G1) x (G4 - G3)`.
    Directed {
        /// The loaded node.
        node: NodeId,
        /// True for a moment.
        moment: bool,
        /// The magnitude.
        magnitude: f64,
        /// The grids that give the direction (2 or 4).
        grids: Vec<NodeId>,
        /// The card.
        card: Card,
    },
}

impl Load {
    /// The card name and where it was defined, for messages.
    pub fn origin(&self) -> (&str, &Source) {
        match self {
            Load::Nodal { moment, source, .. } => (if *moment { "MOMENT" } else { "FORCE" }, source),
            Load::Combination { source, .. } => ("LOAD", source),
            Load::Enforced { card, .. }
            | Load::Gravity { card, .. }
            | Load::Pressure { card, .. }
            | Load::Directed { card, .. } => (&card.name, &card.source),
        }
    }
}

/// The element cards PLOAD2 and PLOAD4 may load (flat shells, corner grids in fields 3 on).
pub const PRESSURE_ELEMENTS: &[&str] = &["CQUAD4", "CTRIA3", "CQUAD2"];

/// The defaults GRDSET gives the blank CP, CD and PS fields of every GRID.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridDefaults {
    /// CP.
    pub cp: CoordId,
    /// CD.
    pub cd: CoordId,
    /// PS.
    pub ps: DofSet,
}

impl Default for GridDefaults {
    fn default() -> Self {
        GridDefaults {
            cp: CoordId::BASIC,
            cd: CoordId::BASIC,
            ps: DofSet::EMPTY,
        }
    }
}

impl GridDefaults {
    /// Read a GRDSET card (`GRDSET, , CP, , , , CD, PS, SEID`).
    pub fn from_card(c: &Card) -> Result<GridDefaults, ModelError> {
        if c.opt_int(8, "SEID")?.is_some_and(|v| v != 0) {
            return Err(c.error(
                ErrorClass::Unsupported,
                "field 8 (SEID) names a superelement; wingdiv has no superelements",
            ));
        }
        Ok(GridDefaults {
            cp: CoordId(c.opt_id(2, "CP")?.unwrap_or(0)),
            cd: CoordId(c.opt_id(6, "CD")?.unwrap_or(0)),
            ps: comps(c, 7, "PS")?,
        })
    }
}

/// The structural model, as read or generated.
#[derive(Debug, Clone, Default)]
pub struct Model {
    /// Nodes by id.
    pub nodes: BTreeMap<NodeId, Node>,
    /// Rectangular coordinate systems.
    pub coords: BTreeMap<CoordId, Cord2R>,
    /// Materials with their source.
    pub materials: BTreeMap<MaterialId, (Material, Source)>,
    /// Property cards by id (read by the element types that use them).
    pub properties: BTreeMap<PropertyId, Card>,
    /// Scalar mass property cards (PMASS) by id: a table of their own in Nastran, so PMASS 1
    /// and PELAS 1 may coexist.
    pub mass_properties: BTreeMap<PropertyId, Card>,
    /// Element cards by id (built by their registered element types).
    pub elements: BTreeMap<ElementId, Card>,
    /// Single-point constraints of all sets.
    pub spcs: Vec<Spc>,
    /// Multipoint constraints of all sets.
    pub mpcs: Vec<Mpc>,
    /// Load sets by id.
    pub loads: BTreeMap<u32, Vec<Load>>,
    /// PARAM values by name.
    pub params: BTreeMap<String, Field>,
    /// Cards kept for other layers (aerodynamics, case-level cards), in input order.
    pub other: Vec<Card>,
    /// Rigid elements by id: a table of their own, as in MSC and NX Nastran (which run decks
    /// with RBE2 1 beside CQUAD4 1, or RBAR 111 beside CONM2 111); unique among themselves.
    pub rigids: BTreeMap<ElementId, RigidElement>,
    /// SPCADD sets: id, the SPC sets it combines, and its card.
    pub spcadds: BTreeMap<u32, (Vec<u32>, Card)>,
    /// MPCADD sets: id, the MPC sets it combines, and its card.
    pub mpcadds: BTreeMap<u32, (Vec<u32>, Card)>,
    /// The GRDSET defaults of blank GRID fields.
    pub grid_defaults: GridDefaults,
    /// Static load cards wingdiv does not apply, by their set id (an error when a subcase
    /// selects the set).
    pub unsupported_loads: BTreeMap<u32, Vec<(String, Source)>>,
    /// Warnings found while reading the model's cards.
    pub warnings: Vec<crate::bulk::ReadIssue>,
}

fn dup(kind: &'static str, id: u32, src: &Source, first: &Source) -> ModelError {
    ModelError::Duplicate {
        source_loc: src.clone(),
        kind,
        id,
        first: first.clone(),
    }
}

fn vec3(c: &Card, i: usize, names: [&str; 3]) -> Result<[f64; 3], ModelError> {
    Ok([
        c.real_or(i, names[0], 0.0)?,
        c.real_or(i + 1, names[1], 0.0)?,
        c.real_or(i + 2, names[2], 0.0)?,
    ])
}

/// A components field (`123456`; blank is none).
pub(crate) fn comps(c: &Card, i: usize, name: &str) -> Result<DofSet, ModelError> {
    match c.field(i) {
        Field::Blank => Ok(DofSet::EMPTY),
        Field::Int(v) => DofSet::from_int(*v).ok_or_else(|| {
            c.error(
                ErrorClass::Range,
                format!("field {i} ({name}) is {v}, expected components from 1..6 such as 123456"),
            )
        }),
        f => Err(c.error(
            ErrorClass::Range,
            format!("field {i} ({name}) is {f}, expected components from 1..6 such as 123456"),
        )),
    }
}

impl Model {
    /// An empty model.
    pub fn new() -> Self {
        Self::default()
    }

    /// Add a node; a duplicate id is an error.
    pub fn add_node(&mut self, node: Node) -> Result<(), ModelError> {
        if let Some(first) = self.nodes.get(&node.id) {
            return Err(dup("GRID", node.id.0, &node.source, &first.source));
        }
        self.nodes.insert(node.id, node);
        Ok(())
    }

    /// Add a node in basic coordinates, with no constraint (for generators and tests).
    pub fn add_grid(&mut self, id: u32, x: [f64; 3]) -> Result<(), ModelError> {
        self.add_node(Node {
            id: NodeId(id),
            cp: CoordId::BASIC,
            x,
            cd: CoordId::BASIC,
            ps: DofSet::EMPTY,
            source: Source::generated("<code>"),
        })
    }

    /// Add a card of any kind the structural model knows (GRID, CORD2R, MAT1/2/8, SPC, SPC1,
    /// MPC, FORCE, MOMENT, LOAD, PARAM, property and registered element cards). Any other card
    /// is kept in [`Model::other`] and `Ok(false)` is returned.
    pub fn add_card(&mut self, c: Card) -> Result<bool, ModelError> {
        match c.name.as_str() {
            "GRID" => {
                let id = NodeId(c.id_field(1, "ID")?);
                let d = self.grid_defaults;
                // Blank CP, CD, PS take the GRDSET defaults (an explicit 0 does not).
                let blank = |i: usize| matches!(c.field(i), Field::Blank);
                if c.opt_int(8, "SEID")?.is_some_and(|v| v != 0) {
                    return Err(c.error(
                        ErrorClass::Unsupported,
                        "field 8 (SEID) names a superelement; wingdiv has no superelements",
                    ));
                }
                let node = Node {
                    id,
                    cp: if blank(2) {
                        d.cp
                    } else {
                        CoordId(c.opt_id(2, "CP")?.unwrap_or(0))
                    },
                    x: vec3(&c, 3, ["X1", "X2", "X3"])?,
                    cd: if blank(6) {
                        d.cd
                    } else {
                        CoordId(c.opt_id(6, "CD")?.unwrap_or(0))
                    },
                    ps: if blank(7) { d.ps } else { comps(&c, 7, "PS")? },
                    source: c.source.clone(),
                };
                self.add_node(node)?;
            }
            "CORD2R" => {
                let id = CoordId(c.id_field(1, "CID")?);
                let cs = Cord2R {
                    id,
                    rid: CoordId(c.opt_id(2, "RID")?.unwrap_or(0)),
                    a: vec3(&c, 3, ["A1", "A2", "A3"])?,
                    b: vec3(&c, 6, ["B1", "B2", "B3"])?,
                    c: vec3(&c, 9, ["C1", "C2", "C3"])?,
                    source: c.source.clone(),
                };
                if let Some(first) = self.coords.get(&id) {
                    return Err(dup("CORD2R", id.0, &c.source, &first.source));
                }
                self.coords.insert(id, cs);
            }
            "MAT1" | "MAT2" | "MAT8" => {
                if let Some(r) = Material::from_card(&c) {
                    let (mid, m) = r?;
                    if let Some(w) = m.warning(mid) {
                        self.warnings.push(crate::bulk::ReadIssue::new(
                            ErrorClass::Material,
                            c.source.clone(),
                            Some(format!("MAT1 {}", mid.0)),
                            w,
                        ));
                    }
                    if let Some((_, first)) = self.materials.get(&mid) {
                        return Err(dup("material", mid.0, &c.source, first));
                    }
                    self.materials.insert(mid, (m, c.source.clone()));
                }
            }
            "SPC" => {
                let set = c.id_field(1, "SID")?;
                for k in 0..2 {
                    let base = 2 + 3 * k;
                    if k > 0 && matches!(c.field(base), Field::Blank) {
                        continue;
                    }
                    let node = NodeId(c.id_field(base, "G")?);
                    let dofs = comps(&c, base + 1, "C")?;
                    let value = c.real_or(base + 2, "D", 0.0)?;
                    self.spcs.push(Spc {
                        set,
                        node,
                        dofs,
                        value,
                        source: c.source.clone(),
                    });
                }
            }
            "SPC1" => {
                let set = c.id_field(1, "SID")?;
                let dofs = comps(&c, 2, "C")?;
                for node in thru_list(&c, 3)? {
                    self.spcs.push(Spc {
                        set,
                        node: NodeId(node),
                        dofs,
                        value: 0.0,
                        source: c.source.clone(),
                    });
                }
            }
            "MPC" => {
                let set = c.id_field(1, "SID")?;
                let mut terms = Vec::new();
                // Fields: SID G1 C1 A1 G2 C2 A2 (blank) | (blank) G3 C3 A3 G4 C4 A4 ...
                let mut i = 2;
                while i + 2 <= c.len() + 2 {
                    if let Field::Blank = c.field(i) {
                        i += 1;
                        continue;
                    }
                    let node = NodeId(c.id_field(i, "G")?);
                    let comp = c.int(i + 1, "C")?;
                    let dof = u8::try_from(comp).ok().and_then(Dof::from_component).ok_or_else(|| {
                        c.error(
                            ErrorClass::Range,
                            format!("component {comp} of {node} is not one of 1..6"),
                        )
                    })?;
                    let coef = c.real(i + 2, "A")?;
                    terms.push(MpcTerm { node, dof, coef });
                    i += 3;
                }
                if terms.is_empty() || terms[0].coef == 0.0 {
                    return Err(c.error(
                        ErrorClass::Other,
                        "the first (dependent) term needs a non-zero coefficient",
                    ));
                }
                self.mpcs.push(Mpc {
                    set,
                    card: "MPC".into(),
                    terms,
                    source: c.source.clone(),
                });
            }
            "FORCE" | "MOMENT" => {
                let set = c.id_field(1, "SID")?;
                let node = NodeId(c.id_field(2, "G")?);
                let cid = CoordId(c.opt_id(3, "CID")?.unwrap_or(0));
                let f = c.real_or(4, "F", 0.0)?;
                let n = vec3(&c, 5, ["N1", "N2", "N3"])?;
                let vector = [f * n[0], f * n[1], f * n[2]];
                let moment = c.name == "MOMENT";
                self.loads.entry(set).or_default().push(Load::Nodal {
                    node,
                    cid,
                    moment,
                    vector,
                    source: c.source.clone(),
                });
            }
            "LOAD" => {
                let set = c.id_field(1, "SID")?;
                let scale = c.real(2, "S")?;
                let mut parts = Vec::new();
                let mut i = 3;
                while i <= c.len() {
                    if let Field::Blank = c.field(i) {
                        i += 2;
                        continue;
                    }
                    parts.push((c.real(i, "Si")?, c.id_field(i + 1, "Li")?));
                    i += 2;
                }
                self.loads.entry(set).or_default().push(Load::Combination {
                    scale,
                    parts,
                    source: c.source.clone(),
                });
            }
            "SPCADD" | "MPCADD" => {
                let set = c.id_field(1, "SID")?;
                let members = thru_list(&c, 2)?;
                if members.is_empty() {
                    return Err(c.error(ErrorClass::Type, "no sets to combine; give S1, S2, ..."));
                }
                if members.contains(&set) {
                    return Err(c.error(ErrorClass::Reference, format!("set {set} combines itself")));
                }
                let map = if c.name == "SPCADD" {
                    &mut self.spcadds
                } else {
                    &mut self.mpcadds
                };
                if let Some((_, first)) = map.get(&set) {
                    return Err(dup(
                        if c.name == "SPCADD" { "SPCADD" } else { "MPCADD" },
                        set,
                        &c.source,
                        &first.source,
                    ));
                }
                map.insert(set, (members, c));
            }
            "SPCD" => {
                let set = c.id_field(1, "SID")?;
                for k in 0..2 {
                    let base = 2 + 3 * k;
                    if k > 0 && matches!(c.field(base), Field::Blank) {
                        continue;
                    }
                    let node = NodeId(c.id_field(base, "G")?);
                    let dofs = comps(&c, base + 1, "C")?;
                    if dofs.is_empty() {
                        return Err(c.error(
                            ErrorClass::Type,
                            format!("field {} (C) is blank; give the enforced components", base + 1),
                        ));
                    }
                    let value = c.real_or(base + 2, "D", 0.0)?;
                    self.loads.entry(set).or_default().push(Load::Enforced {
                        node,
                        dofs,
                        value,
                        card: c.clone(),
                    });
                }
            }
            "GRAV" => {
                let set = c.id_field(1, "SID")?;
                let cid = CoordId(c.opt_id(2, "CID")?.unwrap_or(0));
                let a = c.real(3, "A")?;
                let n = vec3(&c, 4, ["N1", "N2", "N3"])?;
                if n == [0.0; 3] {
                    return Err(c.error(ErrorClass::Range, "N1, N2, N3 are all zero; give the direction"));
                }
                if c.opt_int(7, "MB")?.is_some_and(|v| v > 0) {
                    return Err(c.error(
                        ErrorClass::Unsupported,
                        "field 7 (MB) applies the field to a superelement; wingdiv has no superelements",
                    ));
                }
                self.loads.entry(set).or_default().push(Load::Gravity {
                    cid,
                    vector: [a * n[0], a * n[1], a * n[2]],
                    card: c.clone(),
                });
            }
            "PLOAD2" => {
                let set = c.id_field(1, "SID")?;
                let p = c.real(2, "P")?;
                let elements = thru_list(&c, 3)?.into_iter().map(ElementId).collect::<Vec<_>>();
                if elements.is_empty() {
                    return Err(c.error(ErrorClass::Type, "no elements; give EID1, ... or EID1 THRU EID2"));
                }
                self.loads.entry(set).or_default().push(Load::Pressure {
                    elements,
                    pressures: [p; 4],
                    direction: None,
                    card: c.clone(),
                });
            }
            "PLOAD4" => {
                let set = c.id_field(1, "SID")?;
                let eid = c.id_field(2, "EID")?;
                let p1 = c.real(3, "P1")?;
                let mut pressures = [p1; 4];
                for (k, name) in ["P2", "P3", "P4"].iter().enumerate() {
                    pressures[k + 1] = c.real_or(4 + k, name, p1)?;
                }
                let elements: Vec<ElementId> = match c.field(7) {
                    Field::Str(t) if t == "THRU" => {
                        let last = c.id_field(8, "EID2")?;
                        if last < eid || last - eid > 10_000_000 {
                            return Err(c.error(
                                ErrorClass::Range,
                                format!("THRU {eid} to {last} runs backwards or names over 10,000,000 elements"),
                            ));
                        }
                        (eid..=last).map(ElementId).collect()
                    }
                    Field::Blank => {
                        if !matches!(c.field(8), Field::Blank) {
                            return Err(c.error(
                                ErrorClass::Unsupported,
                                "field 8 (G3/G4) selects a face of a solid element; wingdiv has no solid elements",
                            ));
                        }
                        vec![ElementId(eid)]
                    }
                    Field::Int(_) => {
                        return Err(c.error(
                            ErrorClass::Unsupported,
                            "field 7 (G1) selects a face of a solid element; wingdiv has no solid elements",
                        ));
                    }
                    f => {
                        return Err(c.error(
                            ErrorClass::Type,
                            format!("field 7 is {f}, expected THRU, a grid of a solid face or blank"),
                        ));
                    }
                };
                let cid = c.opt_int(9, "CID")?;
                let n = vec3(&c, 10, ["N1", "N2", "N3"])?;
                let direction = if n == [0.0; 3] {
                    if cid.is_some_and(|v| v != 0) {
                        return Err(c.error(ErrorClass::Range, "CID is given but N1, N2, N3 are all zero"));
                    }
                    None
                } else {
                    Some((CoordId(c.opt_id(9, "CID")?.unwrap_or(0)), n))
                };
                if c.opt_str(13, "SORL")?.is_some() || c.opt_str(14, "LDIR")?.is_some() {
                    return Err(c.error(
                        ErrorClass::Unsupported,
                        "SORL/LDIR (edge or in-plane surface loads) are not supported; give the pressure normal to the element or along N",
                    ));
                }
                self.loads.entry(set).or_default().push(Load::Pressure {
                    elements,
                    pressures,
                    direction,
                    card: c.clone(),
                });
            }
            "FORCE1" | "MOMENT1" | "FORCE2" | "MOMENT2" => {
                let set = c.id_field(1, "SID")?;
                let node = NodeId(c.id_field(2, "G")?);
                let magnitude = c.real(3, "F")?;
                let g = |i: usize, name: &str| c.id_field(i, name).map(NodeId);
                let grids = if c.name.ends_with('1') {
                    vec![g(4, "G1")?, g(5, "G2")?]
                } else if matches!(c.field(7), Field::Blank) {
                    // G4 blank: the direction is (G2 - G1) x (G3 - G1).
                    vec![g(4, "G1")?, g(5, "G2")?, g(4, "G1")?, g(6, "G3")?]
                } else {
                    vec![g(4, "G1")?, g(5, "G2")?, g(6, "G3")?, g(7, "G4")?]
                };
                self.loads.entry(set).or_default().push(Load::Directed {
                    node,
                    moment: c.name.starts_with("MOMENT"),
                    magnitude,
                    grids,
                    card: c.clone(),
                });
            }
            name if crate::rigid::RIGID_CARDS.contains(&name) => {
                let r = RigidElement::from_card(&c)?;
                if let Some(first) = self.rigids.get(&r.id) {
                    return Err(dup("rigid element", r.id.0, &c.source, &first.card.source));
                }
                self.rigids.insert(r.id, r);
            }
            "PARAM" => {
                let name = c
                    .opt_str(1, "N")?
                    .ok_or_else(|| c.error(ErrorClass::Other, "field 1 (N) must name the parameter"))?
                    .to_string();
                self.params.insert(name, c.field(2).clone());
            }
            name if registry::element_type(name).is_some() => {
                let id = ElementId(c.id_field(1, "EID")?);
                if let Some(first) = self.elements.get(&id) {
                    return Err(dup("element", id.0, &c.source, &first.source));
                }
                self.elements.insert(id, c);
            }
            "PMASS" => {
                let id = PropertyId(c.id_field(1, "PID")?);
                if let Some(first) = self.mass_properties.get(&id) {
                    return Err(dup("PMASS", id.0, &c.source, &first.source));
                }
                self.mass_properties.insert(id, c);
            }
            name if registry::is_property_card(name) => {
                let id = PropertyId(c.id_field(1, "PID")?);
                if let Some(first) = self.properties.get(&id) {
                    return Err(dup("property", id.0, &c.source, &first.source));
                }
                self.properties.insert(id, c);
            }
            _ => {
                self.other.push(c);
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// A real PARAM value (or the default).
    pub fn param_real(&self, name: &str, default: f64) -> f64 {
        match self.params.get(name) {
            Some(Field::Real(v)) => *v,
            Some(Field::Int(v)) => *v as f64,
            _ => default,
        }
    }

    /// Resolve coordinate systems and node positions.
    pub fn geometry(&self) -> Result<Geometry, ModelError> {
        let mut frames: HashMap<CoordId, Frame> = HashMap::new();
        frames.insert(CoordId::BASIC, Frame::basic());
        let mut errors = Vec::new();
        // Resolve chains: repeat until no progress.
        let mut pending: Vec<&Cord2R> = self.coords.values().collect();
        while !pending.is_empty() {
            let before = pending.len();
            let mut next = Vec::new();
            for cs in pending {
                match frames.get(&cs.rid) {
                    Some(r) => match cs.resolve(r) {
                        Ok(f) => {
                            frames.insert(cs.id, f);
                        }
                        Err(e) => errors.push(e),
                    },
                    None => next.push(cs),
                }
            }
            if next.len() == before {
                for cs in next {
                    let what = if self.coords.contains_key(&cs.rid) {
                        "its reference system chain is circular".to_string()
                    } else {
                        format!("its reference system RID {} is not defined", cs.rid.0)
                    };
                    errors.push(ModelError::card(
                        ErrorClass::Reference,
                        &cs.source,
                        "CORD2R",
                        Some(cs.id.0 as i64),
                        what,
                    ));
                }
                break;
            }
            pending = next;
        }
        let mut positions = HashMap::with_capacity(self.nodes.len());
        let mut cd = HashMap::with_capacity(self.nodes.len());
        for n in self.nodes.values() {
            let err = |which: &str, c: CoordId| {
                ModelError::card(
                    ErrorClass::Reference,
                    &n.source,
                    "GRID",
                    Some(n.id.0 as i64),
                    format!("its {which} refers to {c}, which is not defined; add a CORD2R card"),
                )
            };
            match (frames.get(&n.cp), frames.get(&n.cd)) {
                (Some(p), Some(d)) => {
                    positions.insert(n.id, p.to_basic_point(&Vector3::from(n.x)));
                    cd.insert(n.id, *d);
                }
                (None, _) => errors.push(err("CP", n.cp)),
                (_, None) => errors.push(err("CD", n.cd)),
            }
        }
        ModelError::collect(errors)?;
        Ok(Geometry { frames, positions, cd })
    }

    /// Cross-reference and check the whole model (frames and node positions, every element
    /// with its nodes, property and material, the nodes and frames of constraints and loads)
    /// and build it: the geometry and the elements come back in a [`BuiltModel`], built once
    /// and shared by every structure made from it. Every problem is collected and reported
    /// together.
    pub fn build(self) -> Result<BuiltModel, ModelError> {
        let parts = self.checked_parts()?;
        Ok(BuiltModel::from_parts(self, parts))
    }

    /// What [`Model::build`] checks and builds, leaving the model with the caller (the deck
    /// reader checks its aerodynamic cards against it too): the geometry, the elements and the
    /// rigid elements' constraint equations.
    pub fn checked_parts(&self) -> Result<BuildParts, ModelError> {
        let geometry = self.geometry()?;
        let mut errors = Vec::new();
        let elements = match self.build_elements(&geometry) {
            Ok(e) => e,
            Err(ModelError::Many(v)) => {
                errors.extend(v);
                Vec::new()
            }
            Err(e) => {
                errors.push(e);
                Vec::new()
            }
        };
        let mut rigid = Vec::new();
        for r in self.rigids.values() {
            match r.equations(&geometry) {
                Ok(e) => rigid.extend(e),
                Err(e) => errors.push(e),
            }
        }
        errors.extend(self.reference_problems(&geometry));
        ModelError::collect(errors)?;
        Ok(BuildParts {
            geometry,
            elements,
            rigid,
        })
    }

    /// The SPC sets an `SPC =` request selects: the sets of an SPCADD, or the set itself.
    pub fn spc_sets(&self, set: u32) -> Vec<u32> {
        self.spcadds.get(&set).map_or_else(|| vec![set], |(v, _)| v.clone())
    }

    /// The MPC sets an `MPC =` request selects: the sets of an MPCADD, or the set itself.
    pub fn mpc_sets(&self, set: u32) -> Vec<u32> {
        self.mpcadds.get(&set).map_or_else(|| vec![set], |(v, _)| v.clone())
    }

    /// The nodes and frames that constraints and loads refer to but the model does not define,
    /// and load combinations of undefined sets.
    fn reference_problems(&self, geometry: &Geometry) -> Vec<ModelError> {
        let mut errors = Vec::new();
        let missing = |card: &str, id: u32, node: NodeId, src: &Source| {
            ModelError::card(
                ErrorClass::Reference,
                src,
                card,
                Some(id as i64),
                format!("refers to {node}, which is not defined; add its GRID card"),
            )
        };
        for s in &self.spcs {
            if !self.nodes.contains_key(&s.node) {
                errors.push(missing("SPC", s.set, s.node, &s.source));
            }
        }
        for m in &self.mpcs {
            for t in &m.terms {
                if !self.nodes.contains_key(&t.node) {
                    errors.push(missing("MPC", m.set, t.node, &m.source));
                }
            }
        }
        for (set, loads) in &self.loads {
            for l in loads {
                match l {
                    Load::Nodal {
                        node,
                        cid,
                        moment,
                        source,
                        ..
                    } => {
                        let card = if *moment { "MOMENT" } else { "FORCE" };
                        if !self.nodes.contains_key(node) {
                            errors.push(missing(card, *set, *node, source));
                        }
                        if geometry.frame(*cid).is_none() {
                            errors.push(ModelError::card(
                                ErrorClass::Reference,
                                source,
                                card,
                                Some(*set as i64),
                                format!("refers to {cid}, which is not defined; add a CORD2R card"),
                            ));
                        }
                    }
                    Load::Combination { parts, source, .. } => {
                        for (_, li) in parts {
                            if !self.loads.contains_key(li) && !self.unsupported_loads.contains_key(li) {
                                errors.push(ModelError::card(
                                    ErrorClass::Reference,
                                    source,
                                    "LOAD",
                                    Some(*set as i64),
                                    format!("combines load set {li}, which is not defined"),
                                ));
                            }
                        }
                    }
                    Load::Enforced { node, card, .. } => {
                        if !self.nodes.contains_key(node) {
                            errors.push(missing(&card.name, *set, *node, &card.source));
                        }
                    }
                    Load::Gravity { cid, card, .. } => {
                        if geometry.frame(*cid).is_none() {
                            errors.push(card.error(
                                ErrorClass::Reference,
                                format!("refers to {cid}, which is not defined; add a CORD2R card"),
                            ));
                        }
                    }
                    Load::Pressure {
                        elements,
                        direction,
                        card,
                        ..
                    } => {
                        let thru = elements.len() > 1;
                        let mut any = false;
                        for e in elements {
                            match self.elements.get(e) {
                                Some(ec) if PRESSURE_ELEMENTS.contains(&ec.name.as_str()) => any = true,
                                Some(ec) => errors.push(card.error(
                                    ErrorClass::Unsupported,
                                    format!(
                                        "loads {} {e}, which takes no pressure in wingdiv (only {})",
                                        ec.name,
                                        PRESSURE_ELEMENTS.join(", ")
                                    ),
                                )),
                                // In a THRU range, missing ids are skipped (as Nastran does).
                                None if thru => {}
                                None => errors.push(card.error(
                                    ErrorClass::Reference,
                                    format!("refers to element {e}, which is not defined"),
                                )),
                            }
                        }
                        if thru && !any {
                            errors.push(card.error(ErrorClass::Reference, "no element of its THRU range is defined"));
                        }
                        if let Some((cid, _)) = direction
                            && geometry.frame(*cid).is_none()
                        {
                            errors.push(card.error(
                                ErrorClass::Reference,
                                format!("refers to {cid}, which is not defined; add a CORD2R card"),
                            ));
                        }
                    }
                    Load::Directed { node, grids, card, .. } => {
                        for n in std::iter::once(node).chain(grids) {
                            if !self.nodes.contains_key(n) {
                                errors.push(missing(&card.name, *set, *n, &card.source));
                            }
                        }
                    }
                }
            }
        }
        for (map, what) in [(&self.spcadds, "SPC or SPC1"), (&self.mpcadds, "MPC")] {
            for (members, card) in map.values() {
                for m in members {
                    let defined = if what == "MPC" {
                        self.mpcs.iter().any(|x| x.set == *m)
                    } else {
                        self.spcs.iter().any(|x| x.set == *m)
                    };
                    if !defined {
                        errors.push(card.error(
                            ErrorClass::Reference,
                            format!("combines set {m}, which has no {what} card"),
                        ));
                    }
                }
            }
        }
        errors
    }

    /// Build every element through its registered type, in parallel (building a shell element
    /// computes its stiffness); the elements come back in id order, and the problems of all
    /// cards are reported together in that order, whatever the number of threads.
    pub fn build_elements(&self, geometry: &Geometry) -> Result<Vec<Box<dyn Element>>, ModelError> {
        use rayon::prelude::*;
        let ctx = BuildContext { model: self, geometry };
        let cards: Vec<&Card> = self.elements.values().collect();
        let built: Vec<Result<Box<dyn Element>, ModelError>> = cards
            .par_iter()
            .with_min_len(64)
            .map(|c| self.build_element(c, &ctx))
            .collect();
        let mut out = Vec::with_capacity(built.len());
        let mut errors = Vec::new();
        for r in built {
            match r {
                Ok(e) => out.push(e),
                Err(e) => errors.push(e),
            }
        }
        ModelError::collect(errors)?;
        Ok(out)
    }

    /// One element card (of this model, or a variant of one: the same nodes and properties)
    /// built through its registered type against this model's properties and `geometry`: the
    /// element of a design change without rebuilding the model (sensitivities).
    pub fn build_card(&self, c: &Card, geometry: &Geometry) -> Result<Box<dyn Element>, ModelError> {
        self.build_element(c, &BuildContext { model: self, geometry })
    }

    /// One element card through its registered type, with its nodes checked.
    fn build_element(&self, c: &Card, ctx: &BuildContext<'_>) -> Result<Box<dyn Element>, ModelError> {
        let Some(t) = registry::element_type(&c.name) else {
            return Err(ModelError::UnknownElement {
                source_loc: c.source.clone(),
                card: c.name.clone(),
                known: registry::element_cards(),
            });
        };
        let e = (t.build)(c, ctx)?;
        let nodes = e.nodes();
        if let Some(n) = nodes.iter().find(|n| !self.nodes.contains_key(n)) {
            // Element types that take no geometry (scalar springs and masses, GENEL) do not
            // look their grids up: check them all here.
            return Err(c.error(
                ErrorClass::Reference,
                format!("refers to {n}, which is not defined; add its GRID card"),
            ));
        }
        if let Some(a) = (1..nodes.len()).find(|&a| nodes[..a].contains(&nodes[a])) {
            return Err(c.error(
                ErrorClass::Geometry,
                format!("connects {} twice; each node may appear once", nodes[a]),
            ));
        }
        Ok(e)
    }
}

/// What [`Model::checked_parts`] builds: the resolved geometry, the elements and the rigid
/// elements' constraint equations.
#[derive(Debug)]
pub struct BuildParts {
    /// Resolved frames and node positions.
    pub geometry: Geometry,
    /// The elements, in element id order.
    pub elements: Vec<Box<dyn Element>>,
    /// The rigid elements' equations, in element id order.
    pub rigid: Vec<Mpc>,
}

/// A model cross-referenced, checked and built ([`Model::build`]): its resolved geometry, its
/// elements and its rigid elements' equations, built once. Cloning it is cheap (shared), so
/// one deck serves every subcase, constraint set and study case.
#[derive(Debug, Clone)]
pub struct BuiltModel {
    /// The model as read or generated.
    pub model: Arc<Model>,
    /// Its resolved frames and node positions.
    pub geometry: Arc<Geometry>,
    /// Its elements, in element id order.
    pub built_elements: Arc<Vec<Box<dyn Element>>>,
    /// The constraint equations of its rigid elements (always in force, whatever the MPC set).
    pub rigid: Arc<Vec<Mpc>>,
}

impl BuiltModel {
    /// A model with the parts [`Model::checked_parts`] gave for it.
    pub fn from_parts(model: Model, parts: BuildParts) -> BuiltModel {
        BuiltModel {
            model: Arc::new(model),
            geometry: Arc::new(parts.geometry),
            built_elements: Arc::new(parts.elements),
            rigid: Arc::new(parts.rigid),
        }
    }
}

impl std::ops::Deref for BuiltModel {
    type Target = Model;
    fn deref(&self) -> &Model {
        &self.model
    }
}

/// Read a list of ids from field `start` on, with `THRU` ranges (`1 THRU 10`).
pub fn thru_list(c: &Card, start: usize) -> Result<Vec<u32>, ModelError> {
    let mut out = Vec::new();
    let mut i = start;
    while i <= c.len() {
        match c.field(i) {
            Field::Blank => i += 1,
            Field::Str(s) if s == "THRU" => {
                let lo = *out.last().ok_or_else(|| {
                    c.error(
                        ErrorClass::Syntax,
                        format!("field {i}: THRU needs a start id before it"),
                    )
                })?;
                let hi = c.id_field(i + 1, "THRU end")?;
                if hi < lo {
                    return Err(c.error(
                        ErrorClass::Range,
                        format!("field {i}: THRU range {lo} to {hi} runs backwards"),
                    ));
                }
                if (hi - lo) as u64 > 10_000_000 {
                    return Err(c.error(
                        ErrorClass::Resource,
                        format!(
                            "field {i}: THRU range {lo} to {hi} names {} ids; the limit is 10,000,000",
                            hi - lo + 1
                        ),
                    ));
                }
                out.extend(lo + 1..=hi);
                i += 2;
            }
            _ => {
                out.push(c.id_field(i, "ID")?);
                i += 1;
            }
        }
    }
    Ok(out)
}

/// Resolved geometry: frames, node positions and displacement frames in basic coordinates.
#[derive(Debug, Clone, Default)]
pub struct Geometry {
    frames: HashMap<CoordId, Frame>,
    positions: HashMap<NodeId, Vector3<f64>>,
    cd: HashMap<NodeId, Frame>,
}

impl Geometry {
    /// A node's basic position.
    pub fn position(&self, n: NodeId) -> Option<Vector3<f64>> {
        self.positions.get(&n).copied()
    }

    /// A resolved frame.
    pub fn frame(&self, c: CoordId) -> Option<Frame> {
        self.frames.get(&c).copied()
    }

    /// A node's displacement frame (CD).
    pub fn displacement_frame(&self, n: NodeId) -> Option<Frame> {
        self.cd.get(&n).copied()
    }
}
