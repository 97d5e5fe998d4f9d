//! The thesis wing box of `shared/BANNERMAN.md` (Bannerman 1978), generated as bulk-data
//! cards with the same ids as `tools/reference/make_decks.py`, so a generated model and the
//! reference decks are the same model.
//!
//! ```text
//!   station k = 0..6 at s = 30k in along e_s = (-sin L, cos L, 0)
//!   front spar: x = -s sin L, y = s cos L;  rear spar: x_front + 25/cos L, same y
//!   upper z = +2, lower z = -2;  node ids 4k+1 FU, 4k+2 FL, 4k+3 RU, 4k+4 RL
//!   skins 101+k (upper), 111+k (lower); spar webs 201+k / 211+k; rib webs 220+k
//!   spar caps 301..336, verticals 400+k / 410+k, rib caps 420+k / 430+k
//! ```
//! Units: inches, pounds, seconds.

use crate::card::{Card, Field};
use crate::error::ErrorClass;
use crate::error::ModelError;
use crate::model::Model;
use crate::source::Source;

/// Aluminum: E (psi).
pub const E_AL_PSI: f64 = 10.5e6;
/// Aluminum: Poisson's ratio.
pub const NU_AL: f64 = 0.3;
/// Aluminum skin thickness (in).
pub const T_SKIN_AL_IN: f64 = 0.0525;
/// Composite ply thickness (in).
pub const T_PLY_IN: f64 = 0.00525;
/// The ply's plane-stress stiffness in fibre axes: Q11, Q12, Q22, Q66 (psi).
pub const Q_PLY_PSI: [f64; 4] = [21.55e6, 0.33e6, 1.75e6, 0.83e6];

/// The skin of the wing.
#[derive(Debug, Clone, PartialEq)]
pub enum Skin {
    /// Aluminum skins, one element per bay.
    Aluminum,
    /// Stacked composite plies, one element per ply per bay (the thesis' deck); each angle
    /// is the ply's fibre angle from the spar axis in degrees, positive toward the leading
    /// edge.
    Plies(Vec<f64>),
    /// Stacked composite plies whose angles change along the span: one ply list per bay
    /// (root first; every list as long), each as in [`Skin::Plies`]. Spanwise regions of a
    /// tailored skin.
    Bays(Vec<Vec<f64>>),
}

impl Skin {
    /// The ply angles of bay `k` (`None` for aluminum).
    pub fn bay_angles(&self, k: usize) -> Option<&[f64]> {
        match self {
            Skin::Aluminum => None,
            Skin::Plies(a) => Some(a),
            Skin::Bays(b) => b.get(k).or(b.last()).map(Vec::as_slice),
        }
    }

    /// The number of plies (0 for aluminum).
    pub fn n_plies(&self) -> usize {
        self.bay_angles(0).map_or(0, <[f64]>::len)
    }
}

/// The skin element.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "lowercase")]
pub enum SkinElement {
    /// NASTRAN's CQUAD2 with PQUAD2, as in the thesis.
    Cquad2,
    /// CQUAD4 with PSHELL.
    Cquad4,
}

impl SkinElement {
    /// Every skin element.
    pub const ALL: &'static [SkinElement] = &[SkinElement::Cquad2, SkinElement::Cquad4];

    /// The name in study files and outputs (`cquad2`, `cquad4`).
    pub fn name(self) -> &'static str {
        match self {
            SkinElement::Cquad2 => "cquad2",
            SkinElement::Cquad4 => "cquad4",
        }
    }

    /// The element of a name ([`Self::name`]).
    pub fn parse(text: &str) -> Option<SkinElement> {
        Self::ALL.iter().copied().find(|e| e.name() == text)
    }
}

impl std::fmt::Display for SkinElement {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Parameters of the generated wing.
#[derive(Debug, Clone, PartialEq)]
pub struct BannermanWing {
    /// Forward sweep of the spar axis (degrees; > 0 forward).
    pub sweep_deg: f64,
    /// Skin definition.
    pub skin: Skin,
    /// Skin element type.
    pub skin_element: SkinElement,
    /// Give the structure mass (for natural modes and flutter): the densities and the
    /// non-structural skin mass of [`WingDimensions`]; `false`: massless (statics and
    /// divergence do not need mass).
    pub mass: bool,
}

impl Default for BannermanWing {
    fn default() -> Self {
        BannermanWing {
            sweep_deg: 0.0,
            skin: Skin::Aluminum,
            skin_element: SkinElement::Cquad4,
            mass: false,
        }
    }
}

/// Every dimension and material of the generated wing; the default is the thesis wing of
/// `shared/BANNERMAN.md`. Used by [`BannermanWing::cards_with`]; also a study file's
/// `[model.thesis]` table (every key optional, unknown keys refused).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WingDimensions {
    /// Number of bays (rib stations 1..=n_bays beyond the root; thesis 6).
    pub n_bays: u32,
    /// Number of spars, evenly spaced across the box width (>= 2; thesis 2).
    pub n_spars: u32,
    /// Elements per bay along the span (>= 1; thesis 1).
    pub span_subdiv: u32,
    /// Elements per spar-to-spar cell along the chord (>= 1; thesis 1).
    pub chord_subdiv: u32,
    /// Spar length along e_s (in; thesis 180), divided into equal bays.
    pub span_in: f64,
    /// Box width perpendicular to the spar axis (in; thesis 25); the streamwise rib length is
    /// `box_width_in / cos(sweep)`.
    pub box_width_in: f64,
    /// Box depth (in; thesis 4: upper skin at z = +2, lower at -2).
    pub depth_in: f64,
    /// Aluminum skin thickness (in; thesis 0.0525).
    pub t_skin_al_in: f64,
    /// Composite ply thickness (in; thesis 0.00525).
    pub t_ply_in: f64,
    /// Spar web thickness (in; thesis 0.06, chosen).
    pub t_spar_web_in: f64,
    /// Rib web thickness (in; thesis 0.04, chosen).
    pub t_rib_web_in: f64,
    /// Spar cap area (in^2; thesis 0.25, chosen).
    pub a_spar_cap_in2: f64,
    /// Rib cap and vertical area (in^2; thesis 0.0625, chosen).
    pub a_rib_cap_in2: f64,
    /// Aluminum Young's modulus (psi; 10.5e6).
    pub e_al_psi: f64,
    /// Aluminum Poisson's ratio (0.3).
    pub nu_al: f64,
    /// The ply's plane-stress stiffness in fibre axes: Q11, Q12, Q22, Q66 (psi).
    pub q_ply_psi: [f64; 4],
    /// Weight density of the aluminum (skins, webs, caps, ribs; lb/in^3; 0.100, 2024/7075).
    /// The thesis gives no mass: this mass model is wingdiv's extension, used only where
    /// [`BannermanWing::mass`] asks for mass (natural modes, flutter).
    pub density_al_lb_in3: f64,
    /// Weight density of the graphite/epoxy plies (lb/in^3; 0.057, about 1.58 g/cm^3, typical
    /// of AS4 and T300 laminates at 60 % fibre volume).
    pub density_ply_lb_in3: f64,
    /// Non-structural mass per unit area of each skin (upper and lower; lb/in^2 as weight;
    /// 0): fuel, paint, systems, spread over the skin elements (the PQUAD2/PSHELL NSM field,
    /// split evenly over a laminate's plies).
    pub nsm_skin_lb_in2: f64,
}

/// Standard gravity (in/s^2): weight densities (lb/in^3) divided by it give the model's mass
/// densities (lbf s^2/in^4).
pub const G_IN_S2: f64 = 386.088_582_677_165_4;

impl Default for WingDimensions {
    fn default() -> Self {
        WingDimensions {
            n_bays: 6,
            n_spars: 2,
            span_subdiv: 1,
            chord_subdiv: 1,
            span_in: 180.0,
            box_width_in: 25.0,
            depth_in: 4.0,
            t_skin_al_in: T_SKIN_AL_IN,
            t_ply_in: T_PLY_IN,
            t_spar_web_in: 0.06,
            t_rib_web_in: 0.04,
            a_spar_cap_in2: 0.25,
            a_rib_cap_in2: 0.0625,
            e_al_psi: E_AL_PSI,
            nu_al: NU_AL,
            q_ply_psi: Q_PLY_PSI,
            density_al_lb_in3: DENSITY_AL_LB_IN3,
            density_ply_lb_in3: DENSITY_PLY_LB_IN3,
            nsm_skin_lb_in2: 0.0,
        }
    }
}

/// Aluminum weight density (lb/in^3), the mass model's default.
pub const DENSITY_AL_LB_IN3: f64 = 0.1;
/// Graphite/epoxy ply weight density (lb/in^3), the mass model's default.
pub const DENSITY_PLY_LB_IN3: f64 = 0.057;

impl WingDimensions {
    /// Bay length along the spar (in).
    pub fn bay_in(&self) -> f64 {
        self.span_in / self.n_bays as f64
    }

    /// Whether the wing uses the thesis' numbering (`tools/reference/make_decks.py`): two
    /// spars, no subdivision and at most 9 bays. Otherwise the refined numbering of the module
    /// documentation applies.
    pub fn is_thesis_layout(&self) -> bool {
        self.n_spars == 2 && self.span_subdiv == 1 && self.chord_subdiv == 1 && self.n_bays <= 9
    }

    /// Number of span rows of nodes (`n_bays * span_subdiv + 1`).
    pub fn n_rows(&self) -> u32 {
        self.n_bays.saturating_mul(self.span_subdiv).saturating_add(1)
    }

    /// Number of chord columns of nodes (`(n_spars - 1) * chord_subdiv + 1`).
    pub fn n_columns(&self) -> u32 {
        (self.n_spars.max(2) - 1)
            .saturating_mul(self.chord_subdiv)
            .saturating_add(1)
    }

    /// Number of grids (upper and lower skin nodes), as u64 so a size check cannot overflow.
    pub fn n_grids(&self) -> u64 {
        2 * (self.n_bays as u64 * self.span_subdiv as u64 + 1)
            * ((self.n_spars.max(2) as u64 - 1) * self.chord_subdiv as u64 + 1)
    }

    /// The id of the node at span row `i`, chord column `j` (upper or lower skin).
    pub fn grid_id(&self, i: u32, j: u32, upper: bool) -> u32 {
        if self.is_thesis_layout() {
            node_id(i, if upper { 0 } else { 1 } + if j == 0 { 0 } else { 2 })
        } else {
            refined_grid_id(self.n_columns(), i, j, upper)
        }
    }

    /// The node of station `k` (0 root .. n_bays tip) at `which` (0 front upper, 1 front lower,
    /// 2 rear upper, 3 rear lower), in either numbering.
    pub fn station_node(&self, k: u32, which: u32) -> u32 {
        let i = k * self.span_subdiv;
        let j = if which >= 2 { self.n_columns() - 1 } else { 0 };
        self.grid_id(i, j, which.is_multiple_of(2))
    }

    /// The upper nodes of stations 1..=n_bays on the front and rear spars, front then rear of
    /// each: the load points of FORCE sets 1.. and of the thesis lattice.
    pub fn load_nodes(&self) -> Vec<u32> {
        (1..=self.n_bays)
            .flat_map(|k| [self.station_node(k, 0), self.station_node(k, 2)])
            .collect()
    }

    /// Every impossible value, each as `name = value: what is expected`.
    pub fn problems(&self) -> Vec<String> {
        let mut v = Vec::new();
        if self.n_bays < 1 {
            v.push(format!("n_bays = {}: expected 1 or more", self.n_bays));
        }
        if self.n_spars < 2 {
            v.push(format!("n_spars = {}: expected 2 or more", self.n_spars));
        }
        if self.span_subdiv < 1 {
            v.push(format!("span_subdiv = {}: expected 1 or more", self.span_subdiv));
        }
        if self.chord_subdiv < 1 {
            v.push(format!("chord_subdiv = {}: expected 1 or more", self.chord_subdiv));
        }
        // 6 DOFs a grid; ids must stay below 2^31 (Nastran's integer fields).
        if self.n_grids() > MAX_GRIDS {
            v.push(format!(
                "n_bays * span_subdiv and (n_spars - 1) * chord_subdiv give {} grids: expected at most {MAX_GRIDS} \
                 (about {} million DOFs); reduce the subdivision",
                self.n_grids(),
                6 * MAX_GRIDS / 1_000_000
            ));
        }
        for (name, x) in [
            ("span_in", self.span_in),
            ("box_width_in", self.box_width_in),
            ("depth_in", self.depth_in),
            ("t_skin_al_in", self.t_skin_al_in),
            ("t_ply_in", self.t_ply_in),
            ("t_spar_web_in", self.t_spar_web_in),
            ("t_rib_web_in", self.t_rib_web_in),
            ("a_spar_cap_in2", self.a_spar_cap_in2),
            ("a_rib_cap_in2", self.a_rib_cap_in2),
            ("e_al_psi", self.e_al_psi),
        ] {
            if !(x.is_finite() && x > 0.0) {
                v.push(format!("{name} = {x}: expected a positive number"));
            }
        }
        for (name, x) in [
            ("density_al_lb_in3", self.density_al_lb_in3),
            ("density_ply_lb_in3", self.density_ply_lb_in3),
            ("nsm_skin_lb_in2", self.nsm_skin_lb_in2),
        ] {
            if !(x.is_finite() && x >= 0.0) {
                v.push(format!(
                    "{name} = {x}: expected a number >= 0 (weight per volume or area, lb)"
                ));
            }
        }
        if !(self.nu_al > -1.0 && self.nu_al < 0.5) {
            v.push(format!("nu_al = {}: expected -1 < nu < 0.5", self.nu_al));
        }
        let q = self.q_ply_psi;
        if !(q[0] > 0.0 && q[2] > 0.0 && q[3] > 0.0 && q[0] * q[2] > q[1] * q[1]) {
            v.push(format!(
                "q_ply_psi = {q:?}: expected Q11, Q22, Q66 > 0 and Q11 Q22 > Q12^2 (positive definite)"
            ));
        }
        v
    }
}

/// Node id of row `i`, column `j` in the refined numbering with `nc` columns.
fn refined_grid_id(nc: u32, i: u32, j: u32, upper: bool) -> u32 {
    1 + 2 * (i * nc + j) + u32::from(!upper)
}

/// The largest refined wing: 5 million grids (30 million DOFs).
pub const MAX_GRIDS: u64 = 5_000_000;

/// Node id of station `k` at `which` (0 FU, 1 FL, 2 RU, 3 RL) in the thesis numbering.
pub fn node_id(k: u32, which: u32) -> u32 {
    4 * k + 1 + which
}

/// The 12 upper nodes where the thesis applies its unit loads, in thesis order
/// (front then rear of stations 1..6).
pub fn upper_load_nodes() -> Vec<u32> {
    upper_nodes(6)
}

/// The upper nodes of stations 1..=n_bays, front then rear of each.
pub fn upper_nodes(n_bays: u32) -> Vec<u32> {
    (1..=n_bays).flat_map(|k| [node_id(k, 0), node_id(k, 2)]).collect()
}

fn c(name: &str, fields: Vec<Field>) -> Card {
    Card::new(name, fields, Source::generated("<bannerman>"))
}

fn i(v: u32) -> Field {
    Field::Int(v as i64)
}

fn r(v: f64) -> Field {
    Field::Real(v)
}

impl BannermanWing {
    /// Node positions by id (thesis dimensions).
    pub fn nodes(&self) -> Vec<(u32, [f64; 3])> {
        self.nodes_with(&WingDimensions::default())
    }

    /// Node positions by id for the given dimensions.
    pub fn nodes_with(&self, dims: &WingDimensions) -> Vec<(u32, [f64; 3])> {
        if !dims.is_thesis_layout() {
            return self.refined_nodes(dims);
        }
        let l = self.sweep_deg.to_radians();
        let h = 0.5 * dims.depth_in;
        let mut out = Vec::new();
        for k in 0..=dims.n_bays {
            let s = dims.bay_in() * k as f64;
            let (xf, y) = (-s * l.sin(), s * l.cos());
            let xr = xf + dims.box_width_in / l.cos();
            out.push((node_id(k, 0), [xf, y, h]));
            out.push((node_id(k, 1), [xf, y, -h]));
            out.push((node_id(k, 2), [xr, y, h]));
            out.push((node_id(k, 3), [xr, y, -h]));
        }
        out
    }

    /// The cards of the wing (thesis dimensions).
    pub fn cards(&self) -> Vec<Card> {
        self.cards_with(&WingDimensions::default())
    }

    /// A mass field: `value` (weight) over g, blank without mass or for 0.
    fn mass_field(&self, weight: f64) -> Field {
        if self.mass && weight > 0.0 {
            r(weight / G_IN_S2)
        } else {
            Field::Blank
        }
    }

    /// The GRID cards of `nodes` then the aluminum MAT1 (id 1; its density field blank
    /// without mass).
    fn grid_and_mat1_cards(&self, nodes: &[(u32, [f64; 3])], dims: &WingDimensions) -> Vec<Card> {
        let mut v = Vec::new();
        for (id, x) in nodes {
            v.push(c("GRID", vec![i(*id), Field::Blank, r(x[0]), r(x[1]), r(x[2])]));
        }
        v.push(c(
            "MAT1",
            vec![
                i(1),
                r(dims.e_al_psi),
                Field::Blank,
                r(dims.nu_al),
                self.mass_field(dims.density_al_lb_in3),
            ],
        ));
        v
    }

    /// The skin property (PQUAD2 or PSHELL id 1) of material `mid`, thickness `t`, with
    /// `nsm_weight` (lb/in^2) as its NSM (the field only where there is mass).
    fn skin_property_card(&self, mid: u32, t: f64, nsm_weight: f64) -> Card {
        let nsm = self.mass_field(nsm_weight);
        let has = !matches!(nsm, Field::Blank);
        match self.skin_element {
            SkinElement::Cquad2 => {
                let mut f = vec![i(1), i(mid), r(t)];
                if has {
                    f.push(nsm);
                }
                c("PQUAD2", f)
            }
            SkinElement::Cquad4 => {
                let mut f = vec![i(1), i(mid), r(t), i(mid), r(1.0)];
                if has {
                    f.extend([Field::Blank, Field::Blank, nsm]);
                }
                c("PSHELL", f)
            }
        }
    }

    /// The aluminum skin property (PQUAD2 or PSHELL id 1, material 1).
    fn aluminum_skin_card(&self, dims: &WingDimensions) -> Card {
        self.skin_property_card(1, dims.t_skin_al_in, dims.nsm_skin_lb_in2)
    }

    /// `PARAM,WDDRILL,HB` for CQUAD4 skins: the thesis study's CQUAD4 skins keep the
    /// Hughes-Brezzi drilling term they were pinned with (`tests/data/study/thesis_pinned.json`),
    /// which was CQUAD4's only drilling treatment before Nastran's uncoupled K6ROT spring became
    /// the default (it moves the CQUAD4 cases' q_D by about 5e-4). CQUAD2 has no drilling
    /// rotation: no card.
    fn drilling_param(&self) -> Option<Card> {
        (self.skin_element == SkinElement::Cquad4)
            .then(|| c("PARAM", vec![Field::Str("WDDRILL".into()), Field::Str("HB".into())]))
    }

    /// The ply property (PQUAD2 or PSHELL, id 1, one ply thick, the skin's NSM split over
    /// `n_plies`) and its MAT2 (id 2, the ply density).
    fn ply_property_cards(&self, dims: &WingDimensions, n_plies: usize) -> [Card; 2] {
        let q = dims.q_ply_psi;
        [
            self.skin_property_card(2, dims.t_ply_in, dims.nsm_skin_lb_in2 / n_plies.max(1) as f64),
            c(
                "MAT2",
                vec![
                    i(2),
                    r(q[0]),
                    r(q[1]),
                    r(0.0),
                    r(q[2]),
                    r(0.0),
                    r(q[3]),
                    self.mass_field(dims.density_ply_lb_in3),
                ],
            ),
        ]
    }

    /// The cards of the wing with the given dimensions and materials: the thesis numbering
    /// where [`WingDimensions::is_thesis_layout`], else the refined one (see the module
    /// documentation). Check [`WingDimensions::problems`] first ([`BannermanWing::model_with`]
    /// does).
    pub fn cards_with(&self, dims: &WingDimensions) -> Vec<Card> {
        if !dims.is_thesis_layout() {
            return self.refined_cards(dims);
        }
        let nb = dims.n_bays;
        let nodes = self.nodes_with(dims);
        let mut v = self.grid_and_mat1_cards(&nodes, dims);
        v.extend(self.drilling_param());
        let skins: Vec<(u32, [u32; 4])> = (0..nb)
            .map(|k| {
                (
                    101 + k,
                    [node_id(k, 0), node_id(k, 2), node_id(k + 1, 2), node_id(k + 1, 0)],
                )
            })
            .chain((0..nb).map(|k| {
                (
                    111 + k,
                    [node_id(k, 1), node_id(k, 3), node_id(k + 1, 3), node_id(k + 1, 1)],
                )
            }))
            .collect();
        let skin_card = match self.skin_element {
            SkinElement::Cquad2 => "CQUAD2",
            SkinElement::Cquad4 => "CQUAD4",
        };
        let pos = |id: u32| nodes.iter().find(|n| n.0 == id).map(|n| n.1).unwrap_or([0.0; 3]);
        match &self.skin {
            Skin::Aluminum => {
                for (eid, g) in &skins {
                    v.push(c(skin_card, vec![i(*eid), i(1), i(g[0]), i(g[1]), i(g[2]), i(g[3])]));
                }
                v.push(self.aluminum_skin_card(dims));
            }
            Skin::Plies(_) | Skin::Bays(_) => {
                let n_plies = self.skin.n_plies();
                for p in 0..n_plies {
                    for (k, (eid, g)) in skins.iter().enumerate() {
                        // skins: the upper skin's bays, then the lower skin's
                        let theta = self
                            .skin
                            .bay_angles(k % nb as usize)
                            .and_then(|a| a.get(p))
                            .copied()
                            .unwrap_or(0.0);
                        let th = self.material_angle_deg(pos(g[0]), pos(g[1]), theta);
                        let eid = 1000 * (p as u32 + 1) + eid;
                        v.push(c(
                            skin_card,
                            vec![i(eid), i(1), i(g[0]), i(g[1]), i(g[2]), i(g[3]), r(th)],
                        ));
                    }
                }
                v.extend(self.ply_property_cards(dims, n_plies));
            }
        }
        for k in 0..nb {
            v.push(c(
                "CSHEAR",
                vec![
                    i(201 + k),
                    i(2),
                    i(node_id(k, 0)),
                    i(node_id(k + 1, 0)),
                    i(node_id(k + 1, 1)),
                    i(node_id(k, 1)),
                ],
            ));
        }
        for k in 0..nb {
            v.push(c(
                "CSHEAR",
                vec![
                    i(211 + k),
                    i(2),
                    i(node_id(k, 2)),
                    i(node_id(k + 1, 2)),
                    i(node_id(k + 1, 3)),
                    i(node_id(k, 3)),
                ],
            ));
        }
        for k in 1..=nb {
            v.push(c(
                "CSHEAR",
                vec![
                    i(220 + k),
                    i(3),
                    i(node_id(k, 0)),
                    i(node_id(k, 2)),
                    i(node_id(k, 3)),
                    i(node_id(k, 1)),
                ],
            ));
        }
        v.push(c("PSHEAR", vec![i(2), i(1), r(dims.t_spar_web_in)]));
        v.push(c("PSHEAR", vec![i(3), i(1), r(dims.t_rib_web_in)]));
        for (base, w) in [(301, 0), (311, 1), (321, 2), (331, 3)] {
            for k in 0..nb {
                v.push(c(
                    "CROD",
                    vec![i(base + k), i(4), i(node_id(k, w)), i(node_id(k + 1, w))],
                ));
            }
        }
        for k in 0..=nb {
            v.push(c("CROD", vec![i(400 + k), i(5), i(node_id(k, 0)), i(node_id(k, 1))]));
            v.push(c("CROD", vec![i(410 + k), i(5), i(node_id(k, 2)), i(node_id(k, 3))]));
        }
        for k in 1..=nb {
            v.push(c("CROD", vec![i(420 + k), i(5), i(node_id(k, 0)), i(node_id(k, 2))]));
            v.push(c("CROD", vec![i(430 + k), i(5), i(node_id(k, 1)), i(node_id(k, 3))]));
        }
        v.push(c("PROD", vec![i(4), i(1), r(dims.a_spar_cap_in2), r(0.0)]));
        v.push(c("PROD", vec![i(5), i(1), r(dims.a_rib_cap_in2), r(0.0)]));
        v.push(c("SPC1", vec![i(1), i(123456), i(1), i(2), i(3), i(4)]));
        for (n, g) in upper_nodes(nb).iter().enumerate() {
            v.push(c(
                "FORCE",
                vec![i(n as u32 + 1), i(*g), i(0), r(1.0), r(0.0), r(0.0), r(1.0)],
            ));
        }
        v
    }

    /// Node positions of a refined wing (refined numbering), in id order.
    fn refined_nodes(&self, dims: &WingDimensions) -> Vec<(u32, [f64; 3])> {
        let id = |i: u32, j: u32, up: bool| refined_grid_id(dims.n_columns(), i, j, up);
        let l = self.sweep_deg.to_radians();
        let h = 0.5 * dims.depth_in;
        let (nr, nc) = (dims.n_rows(), dims.n_columns());
        let mut out = Vec::with_capacity(2 * (nr * nc) as usize);
        for i in 0..nr {
            let s = dims.span_in * i as f64 / (nr - 1).max(1) as f64;
            let (xf, y) = (-s * l.sin(), s * l.cos());
            for j in 0..nc {
                let x = xf + dims.box_width_in * j as f64 / (nc - 1) as f64 / l.cos();
                out.push((id(i, j, true), [x, y, h]));
                out.push((id(i, j, false), [x, y, -h]));
            }
        }
        out
    }

    /// The cards in the refined numbering whatever the dimensions (the thesis layout
    /// included: the same wing as [`BannermanWing::cards_with`] under other ids, which is how
    /// the refined numbering is checked against the thesis'). Check
    /// [`WingDimensions::problems`] first.
    pub fn refined_cards(&self, dims: &WingDimensions) -> Vec<Card> {
        let (nr, nc) = (dims.n_rows(), dims.n_columns());
        let (ss, cs) = (dims.span_subdiv.max(1), dims.chord_subdiv.max(1));
        let g = |i: u32, j: u32, up: bool| refined_grid_id(nc, i, j, up);
        let nodes = self.refined_nodes(dims);
        let mut v = self.grid_and_mat1_cards(&nodes, dims);
        v.extend(self.drilling_param());
        let mut eid = 0u32;
        let mut next = || {
            eid += 1;
            eid
        };
        let skins: Vec<[u32; 4]> = [true, false]
            .into_iter()
            .flat_map(|up| {
                (0..nr - 1).flat_map(move |a| {
                    (0..nc - 1).map(move |b| [g(a, b, up), g(a, b + 1, up), g(a + 1, b + 1, up), g(a + 1, b, up)])
                })
            })
            .collect();
        let skin_card = match self.skin_element {
            SkinElement::Cquad2 => "CQUAD2",
            SkinElement::Cquad4 => "CQUAD4",
        };
        let l = self.sweep_deg.to_radians();
        // Every skin quad's G1 -> G2 edge runs streamwise (+x), as in the thesis wing.
        let edge = [0.0, 0.0, 0.0];
        let streamwise = [1.0, 0.0, 0.0];
        match &self.skin {
            Skin::Aluminum => {
                for q in &skins {
                    v.push(c(skin_card, vec![i(next()), i(1), i(q[0]), i(q[1]), i(q[2]), i(q[3])]));
                }
                v.push(self.aluminum_skin_card(dims));
            }
            Skin::Plies(_) | Skin::Bays(_) => {
                let n_plies = self.skin.n_plies();
                // skins: per skin (upper, lower), span rows a, chord columns b; bay = a / ss
                let per_skin = ((nr - 1) * (nc - 1)) as usize;
                for p in 0..n_plies {
                    for (k, q) in skins.iter().enumerate() {
                        let bay = ((k % per_skin) / (nc - 1) as usize) / ss as usize;
                        let theta = self.skin.bay_angles(bay).and_then(|a| a.get(p)).copied().unwrap_or(0.0);
                        let th = self.material_angle_deg(edge, streamwise, theta);
                        v.push(c(
                            skin_card,
                            vec![i(next()), i(1), i(q[0]), i(q[1]), i(q[2]), i(q[3]), r(th)],
                        ));
                    }
                }
                v.extend(self.ply_property_cards(dims, n_plies));
            }
        }
        let spars: Vec<u32> = (0..dims.n_spars).map(|m| m * cs).collect();
        let ribs: Vec<u32> = (1..=dims.n_bays).map(|k| k * ss).collect();
        for &j in &spars {
            for a in 0..nr - 1 {
                let f = vec![
                    i(next()),
                    i(2),
                    i(g(a, j, true)),
                    i(g(a + 1, j, true)),
                    i(g(a + 1, j, false)),
                    i(g(a, j, false)),
                ];
                v.push(c("CSHEAR", f));
            }
        }
        for &a in &ribs {
            for j in 0..nc - 1 {
                let f = vec![
                    i(next()),
                    i(3),
                    i(g(a, j, true)),
                    i(g(a, j + 1, true)),
                    i(g(a, j + 1, false)),
                    i(g(a, j, false)),
                ];
                v.push(c("CSHEAR", f));
            }
        }
        v.push(c("PSHEAR", vec![i(2), i(1), r(dims.t_spar_web_in)]));
        v.push(c("PSHEAR", vec![i(3), i(1), r(dims.t_rib_web_in)]));
        for &j in &spars {
            for up in [true, false] {
                for a in 0..nr - 1 {
                    v.push(c("CROD", vec![i(next()), i(4), i(g(a, j, up)), i(g(a + 1, j, up))]));
                }
            }
        }
        for &j in &spars {
            for a in 0..nr {
                let pid = if a.is_multiple_of(ss) { 5 } else { 6 };
                v.push(c("CROD", vec![i(next()), i(pid), i(g(a, j, true)), i(g(a, j, false))]));
            }
        }
        for &a in &ribs {
            for j in (0..nc).filter(|j| !j.is_multiple_of(cs)) {
                v.push(c("CROD", vec![i(next()), i(7), i(g(a, j, true)), i(g(a, j, false))]));
            }
        }
        for &a in &ribs {
            for up in [true, false] {
                for j in 0..nc - 1 {
                    v.push(c("CROD", vec![i(next()), i(5), i(g(a, j, up)), i(g(a, j + 1, up))]));
                }
            }
        }
        v.push(c("PROD", vec![i(4), i(1), r(dims.a_spar_cap_in2), r(0.0)]));
        v.push(c("PROD", vec![i(5), i(1), r(dims.a_rib_cap_in2), r(0.0)]));
        let ds = dims.span_in / (nr - 1).max(1) as f64;
        let dc = dims.box_width_in / l.cos() / (nc - 1) as f64;
        if ss > 1 {
            v.push(c("PROD", vec![i(6), i(1), r(dims.t_spar_web_in * ds), r(0.0)]));
        }
        if cs > 1 {
            v.push(c("PROD", vec![i(7), i(1), r(dims.t_rib_web_in * dc), r(0.0)]));
        }
        v.push(c(
            "SPC1",
            vec![i(1), i(123456), i(1), Field::Str("THRU".into()), i(2 * nc)],
        ));
        let loads = (1..=dims.n_bays).flat_map(|k| [g(k * ss, 0, true), g(k * ss, nc - 1, true)]);
        for (n, gid) in loads.enumerate() {
            v.push(c(
                "FORCE",
                vec![i(n as u32 + 1), i(gid), i(0), r(1.0), r(0.0), r(0.0), r(1.0)],
            ));
        }
        v
    }

    /// The element material angle (degrees from the G1->G2 edge, about +z) that puts the
    /// fibre at `theta_deg` from the spar axis e_s, positive toward the leading edge.
    pub fn material_angle_deg(&self, g1: [f64; 3], g2: [f64; 3], theta_deg: f64) -> f64 {
        let l = self.sweep_deg.to_radians();
        let fibre = (std::f64::consts::FRAC_PI_2 + l + theta_deg.to_radians()).to_degrees();
        let edge = (g2[1] - g1[1]).atan2(g2[0] - g1[0]).to_degrees();
        let a = fibre - edge;
        (a + 180.0).rem_euclid(360.0) - 180.0
    }

    /// The model, with SPC set 1 (root clamp) and load sets 1..12 (unit +z at the upper
    /// nodes in thesis order).
    pub fn model(&self) -> Result<Model, ModelError> {
        self.model_with(&WingDimensions::default())
    }

    /// The model with the given dimensions; impossible dimensions are an error listing each.
    pub fn model_with(&self, dims: &WingDimensions) -> Result<Model, ModelError> {
        let mut problems = dims.problems();
        if let Skin::Bays(b) = &self.skin {
            if b.len() != dims.n_bays as usize {
                problems.push(format!(
                    "{} ply lists for {} bays: give one per bay",
                    b.len(),
                    dims.n_bays
                ));
            }
            if b.iter().any(|l| l.len() != b[0].len() || l.is_empty()) {
                problems.push("the bays' ply lists differ in length: every bay needs the same number of plies".into());
            }
        }
        ModelError::collect(
            problems
                .into_iter()
                .map(|p| c("GENERATOR", vec![]).error(ErrorClass::Range, format!("thesis wing generator: {p}")))
                .collect(),
        )?;
        let mut m = Model::new();
        for card in self.cards_with(dims) {
            m.add_card(card)?;
        }
        Ok(m)
    }
}

/// The thesis' case 1 (all 10 plies at theta) and case 2 (7 at theta, then 90, +45, -45
/// relative to the spar axis) ply lists, bottom to top.
pub fn layup(case: u32, theta_deg: f64) -> Vec<f64> {
    match case {
        1 => vec![theta_deg; 10],
        _ => {
            let mut v = vec![theta_deg; 7];
            v.extend([90.0, 45.0, -45.0]);
            v
        }
    }
}
