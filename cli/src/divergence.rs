//! `wingdiv divergence`: the DIVERG requests of a Nastran deck (SOL 144 static divergence).

use crate::output;
use anyhow::{Context, Result};
use serde_json::{Value, json};
use std::path::PathBuf;
use wingdiv_aero::Symmetry;
use wingdiv_aero::divergence::{ROOT_RESIDUAL_LIMIT, RootKind};
use wingdiv_aero::nastran::{DeckDivergence, DivergenceOptions, run_deck};
use wingdiv_core::bulk::{Deck, ReadOptions};

/// Arguments of `wingdiv divergence`.
#[derive(clap::Args, Debug)]
pub struct DivergenceArgs {
    /// The Nastran deck: case control `DIVERG = n` per subcase, a DIVERG card (NROOT, Mach
    /// numbers), CAERO1/CAERO4 panels and SPLINE1/SPLINE2 cards.
    pub deck: PathBuf,
    /// The aerodynamic model (see `wingdiv plugins`). Default: strip-theory when the deck has
    /// only CAERO4 panels (with Nastran's sweep correction), else vortex-lattice (the steady
    /// doublet lattice) for CAERO1.
    #[arg(long)]
    pub aero: Option<String>,
    /// Model settings as a JSON object (replaces the defaults taken from the deck).
    #[arg(long)]
    pub settings: Option<String>,
    /// Mirror image about the aerodynamic x-z plane: none, sym or anti (default: AEROS
    /// SYMXZ; ignored by strip theory).
    #[arg(long)]
    pub symmetry: Option<String>,
    /// Density for the divergence speed sqrt(2 q / rho), in the model's units (default: AERO
    /// RHOREF; no speed without either).
    #[arg(long)]
    pub rho: Option<f64>,
    /// Also run the thesis' power iteration and report its trace.
    #[arg(long)]
    pub power: bool,
    /// Unknown cards are errors.
    #[arg(long)]
    pub strict: bool,
    /// Write the results as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// A finite number, else null (no NaN or inf in the JSON).
fn num(v: f64) -> Value {
    if v.is_finite() { json!(v) } else { Value::Null }
}

fn kind(k: RootKind) -> &'static str {
    match k {
        RootKind::Divergence => "divergence",
        RootKind::Negative => "negative",
        RootKind::Complex => "complex",
    }
}

/// The JSON document of a run.
pub fn to_json(r: &DeckDivergence) -> Value {
    let requests: Vec<Value> = r
        .requests
        .iter()
        .map(|q| {
            let roots: Vec<Value> = q
                .roots
                .iter()
                .map(|x| {
                    let mut v = json!({
                        "q": num(x.root.q),
                        "kind": kind(x.root.kind),
                        "imag": num(x.root.imag),
                        "speed": x.speed.map_or(Value::Null, num),
                        "residual": num(x.root.residual),
                        "operator_residual": num(x.root.operator_residual),
                        "converged": x.root.converged,
                    });
                    if x.root.kind == RootKind::Divergence {
                        v["mode"] = json!(
                            r.box_ids
                                .iter()
                                .zip(&x.root.mode)
                                .map(|(id, a)| json!({"box": id, "alpha": num(*a)}))
                                .collect::<Vec<_>>()
                        );
                    }
                    if let Some(u) = &x.displacements {
                        v["displacements"] = json!(
                            u.nodes()
                                .iter()
                                .map(|n| {
                                    let (t, rr) = (u.translation(*n), u.rotation(*n));
                                    json!({"grid": n.0, "t": t.map(num), "r": rr.map(num)})
                                })
                                .collect::<Vec<_>>()
                        );
                    }
                    v
                })
                .collect();
            let mut v = json!({
                "subcase": q.subcase,
                "diverg": q.diverg,
                "mach": q.mach,
                "nroot": q.nroot,
                "diverges": q.diverges(),
                "q_divergence": q.all.q_divergence().map_or(Value::Null, num),
                "residual_limit": ROOT_RESIDUAL_LIMIT,
                "warnings": q.all.warnings(),
                "roots": roots,
            });
            if let Some(p) = &q.power {
                v["power"] = json!({
                    "converged": p.converged,
                    "q": num(p.q),
                    "iterations": p.trace.len(),
                    "trace": p.trace.iter().map(|f| num(*f)).collect::<Vec<_>>(),
                });
            }
            v
        })
        .collect();
    json!({
        "aero_model": r.aero_model,
        "symmetry": r.symmetry.name(),
        "rho": r.rho.map_or(Value::Null, num),
        "notes": r.notes,
        "requests": requests,
    })
}

/// Run the command.
pub fn run(a: &DivergenceArgs) -> Result<()> {
    let deck = Deck::read(&a.deck).map_err(|e| anyhow::anyhow!("{e}"))?;
    let l = deck
        .into_model(ReadOptions { strict: a.strict })
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    for w in &l.warnings {
        eprintln!("warning: {w}");
    }
    let settings = match &a.settings {
        Some(s) => serde_json::from_str(s).with_context(|| format!("--settings '{s}' is not JSON"))?,
        None => Value::Null,
    };
    let options = DivergenceOptions {
        aero_model: a.aero.clone(),
        settings,
        symmetry: a.symmetry.as_deref().map(Symmetry::parse).transpose()?,
        power: a.power.then_some((1000, 1e-10)),
        rho: a.rho,
        ..Default::default()
    };
    let r = run_deck(&l, &options).with_context(|| format!("{}", a.deck.display()))?;
    // A root that failed its residual check is listed flagged, never as the divergence root.
    for q in &r.requests {
        for w in q.all.warnings() {
            eprintln!("warning: {}: subcase {}: {w}", a.deck.display(), q.subcase);
        }
    }
    if let Some(p) = &a.json {
        return output::write_atomic(p, &serde_json::to_string_pretty(&to_json(&r))?);
    }
    println!(
        "{}: {} aerodynamics, symmetry {}",
        a.deck.display(),
        r.aero_model,
        r.symmetry.name()
    );
    for n in &r.notes {
        println!("  note: {n}");
    }
    for q in &r.requests {
        println!(
            "subcase {} DIVERG {} Mach {}: {}",
            q.subcase,
            q.diverg,
            q.mach,
            match q.all.q_divergence() {
                Some(qd) => format!("diverges at q = {qd:.7}"),
                None => "no divergence (no real positive root)".into(),
            }
        );
        println!(
            "  {:>4} {:>11} {:>16} {:>14} {:>14} {:>10} {:>9}",
            "root", "kind", "q", "imag", "speed", "residual", "converged"
        );
        for (k, x) in q.roots.iter().enumerate() {
            println!(
                "  {:>4} {:>11} {:>16.7} {:>14.6e} {:>14} {:>10.1e} {:>9}",
                k + 1,
                kind(x.root.kind),
                x.root.q,
                x.root.imag,
                x.speed.map_or("-".to_string(), |s| format!("{s:.4}")),
                x.root.residual,
                if x.root.converged { "yes" } else { "NO" }
            );
        }
        if let Some(p) = &q.power {
            println!(
                "  power iteration: q = {:.7} after {} iterations ({})",
                p.q,
                p.trace.len(),
                if p.converged { "converged" } else { "not converged" }
            );
        }
    }
    Ok(())
}
