//! The built-in thesis wing: structure, flexibility at the loaded upper nodes, and modes.
//!
//! This is what `wingdiv` runs with no arguments until the built-in divergence study lands.

use crate::output;
use anyhow::Result;
use serde_json::json;
use std::path::Path;
use wingdiv_core::bulk::{CaseControl, FieldFormat, Requests, write_deck};
use wingdiv_core::generate::bannerman::{BannermanWing, upper_load_nodes};
use wingdiv_core::{Dof, DofRef, MassKind, NodeId, SolveOptions, Structure};

/// Aluminum density as a mass density (lbf s^2 / in^4): 0.1 lb/in^3 over g = 386.1 in/s^2.
const RHO_AL: f64 = 0.1 / 386.1;

/// Write `model` to `path` as a SOL 101 deck (small fields, written atomically) under `case`
/// with one subcase per node of `load_nodes`: subcase and LOAD id k + 1, labelled
/// `UNIT FZ AT GRID n`.
pub(crate) fn write_unit_load_deck(
    path: &Path,
    mut case: CaseControl,
    load_nodes: &[u32],
    model: &wingdiv_core::Model,
) -> Result<()> {
    for (k, n) in load_nodes.iter().enumerate() {
        let id = k as u32 + 1;
        let r = Requests {
            load: Some(id),
            label: Some(format!("UNIT FZ AT GRID {n}")),
            ..Default::default()
        };
        case.subcases.push((id, r));
    }
    output::write_atomic_with(path, |w| {
        Ok(write_deck(
            &["SOL 101".to_string()],
            &case,
            model,
            FieldFormat::Small,
            w,
        )?)
    })
}

/// Build the aluminum thesis wing at `sweep_deg`, print its flexibility and lowest modes.
pub fn run(sweep_deg: f64, json_path: Option<&Path>, export_bdf: Option<&Path>) -> Result<()> {
    let wing = BannermanWing {
        sweep_deg,
        rho: RHO_AL,
        ..Default::default()
    };
    let model = wing.model()?;
    if let Some(p) = export_bdf {
        let mut case = CaseControl::default();
        case.global.spc = Some(1);
        case.global.title = Some(format!("BANNERMAN THESIS WING, ALUMINUM, SWEEP {sweep_deg} DEG"));
        write_unit_load_deck(p, case, &upper_load_nodes(), &model)?;
        eprintln!("wrote {}", p.display());
    }
    let s = Structure::new(
        &model,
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
    let c = s.flexibility(&dofs, &dofs)?;
    let modes = s.modes(6, MassKind::Lumped)?;
    println!("Bannerman thesis wing box, aluminum CQUAD4 skins, forward sweep {sweep_deg} deg");
    println!(
        "  {} nodes, {} elements, {} solver DOFs, {} DOFs constrained automatically",
        model.nodes.len(),
        s.elements.len(),
        s.n_f(),
        s.autospc.len()
    );
    println!("  vertical flexibility at the loaded upper nodes (in/lbf), diagonal:");
    for (k, d) in dofs.iter().enumerate() {
        println!("    grid {:>3}  {:.6e}", d.node.0, c[(k, k)]);
    }
    println!("  lowest natural frequencies (Hz, lumped mass, 0.1 lb/in^3):");
    for (k, f) in modes.frequencies_hz.iter().enumerate() {
        println!("    mode {}  {:>10.4}", k + 1, f);
    }
    if let Some(p) = json_path {
        let v = json!({
            "sweep_deg": sweep_deg,
            "flexibility_in_per_lbf": {"grids": dofs.iter().map(|d| d.node.0).collect::<Vec<_>>(),
                "matrix": (0..c.nrows()).map(|i| (0..c.ncols()).map(|j| c[(i, j)]).collect::<Vec<_>>()).collect::<Vec<_>>()},
            "modes": output::modes_json(&modes)["modes"],
        });
        output::write_atomic(p, &serde_json::to_string_pretty(&v)?)?;
    }
    Ok(())
}
