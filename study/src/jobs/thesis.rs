//! The thesis wing (`wingdiv thesis`): the aluminum wing box of BANNERMAN.md at a sweep, its
//! vertical flexibility at the loaded upper nodes and its lowest modes, and the wing as a
//! static unit-load deck.

use super::JobError;
use serde_json::{Value, json};
use std::path::Path;
use wingdiv_core::bulk::{CaseControl, FieldFormat, Requests, write_deck};
use wingdiv_core::generate::bannerman::{BannermanWing, G_IN_S2, WingDimensions, upper_load_nodes};
use wingdiv_core::{Dof, DofRef, MassKind, Model, Modes, NodeId, SolveOptions, Structure};

/// Aluminum density as a mass density (lbf s^2 / in^4): 0.1 lb/in^3 over g = 386.1 in/s^2,
/// as in the reference decks (`tools/reference/make_decks.py`); the generator's mass model
/// divides weight densities by its own g, so the weight density it is given is this times
/// that g.
const RHO_AL: f64 = 0.1 / 386.1;

/// Write `model` to `path` as a SOL 101 deck (small fields, written whole or not at all) under
/// `case`, with one subcase per node of `load_nodes`: subcase and LOAD id k + 1, labelled
/// `UNIT FZ AT GRID n`.
pub fn write_unit_load_deck(
    path: &Path,
    mut case: CaseControl,
    load_nodes: &[u32],
    model: &Model,
) -> Result<(), JobError> {
    for (k, n) in load_nodes.iter().enumerate() {
        let id = k as u32 + 1;
        let r = Requests {
            load: Some(id),
            label: Some(format!("UNIT FZ AT GRID {n}")),
            ..Default::default()
        };
        case.subcases.push((id, r));
    }
    wingdiv_core::fsio::write_atomic_with(path, |w| {
        write_deck(&["SOL 101".to_string()], &case, model, &[], FieldFormat::Small, w)
    })?;
    Ok(())
}

/// The thesis wing at one sweep.
#[derive(Debug)]
pub struct ThesisRun {
    /// Forward sweep (deg).
    pub sweep_deg: f64,
    /// Number of grids.
    pub n_nodes: usize,
    /// Number of elements.
    pub n_elements: usize,
    /// Solver DOFs.
    pub n_free_dofs: usize,
    /// DOFs AUTOSPC constrained.
    pub n_autospc: usize,
    /// The loaded upper nodes' vertical DOFs.
    pub dofs: Vec<DofRef>,
    /// Vertical flexibility at them (in/lbf), `dofs` x `dofs`.
    pub flexibility: nalgebra::DMatrix<f64>,
    /// The lowest six modes (lumped mass, 0.1 lb/in^3).
    pub modes: Modes,
}

/// Build the aluminum thesis wing at `sweep_deg` (writing it as a unit-load deck to
/// `export_bdf` when given) and solve its flexibility and lowest modes.
pub fn run(sweep_deg: f64, export_bdf: Option<&Path>) -> Result<ThesisRun, JobError> {
    let wing = BannermanWing {
        sweep_deg,
        mass: true,
        ..Default::default()
    };
    let model = wing.model_with(&WingDimensions {
        density_al_lb_in3: RHO_AL * G_IN_S2,
        ..WingDimensions::default()
    })?;
    if let Some(p) = export_bdf {
        let mut case = CaseControl::default();
        case.global.spc = Some(1);
        case.global.title = Some(format!("BANNERMAN THESIS WING, ALUMINUM, SWEEP {sweep_deg} DEG"));
        write_unit_load_deck(p, case, &upper_load_nodes(), &model)?;
    }
    let n_nodes = model.nodes.len();
    let s = Structure::new(
        &model.build()?,
        &SolveOptions {
            spc_set: Some(1),
            ..Default::default()
        },
    )?;
    let dofs: Vec<DofRef> = upper_load_nodes()
        .into_iter()
        .map(|n| DofRef {
            node: NodeId(n),
            dof: Dof::Uz,
        })
        .collect();
    let flexibility = s.flexibility(&dofs, &dofs)?;
    let modes = s.modes(6, MassKind::Lumped)?;
    Ok(ThesisRun {
        sweep_deg,
        n_nodes,
        n_elements: s.elements.len(),
        n_free_dofs: s.n_f(),
        n_autospc: s.autospc.len(),
        dofs,
        flexibility,
        modes,
    })
}

impl ThesisRun {
    /// The `wingdiv thesis --json` document: `{"sweep_deg", "flexibility_in_per_lbf":
    /// {"grids", "matrix"}, "modes"}`.
    pub fn document(&self) -> Value {
        let c = &self.flexibility;
        json!({
            "sweep_deg": self.sweep_deg,
            "flexibility_in_per_lbf": {"grids": self.dofs.iter().map(|d| d.node.0).collect::<Vec<_>>(),
                "matrix": (0..c.nrows()).map(|i| (0..c.ncols()).map(|j| c[(i, j)]).collect::<Vec<_>>()).collect::<Vec<_>>()},
            "modes": super::deck::modes_json(&self.modes)["modes"],
        })
    }
}
