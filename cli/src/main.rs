//! `wingdiv`: static aeroelastic divergence of wings. A thin clap front; the work is done in
//! the library crates.

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};
use wingdiv_core::bulk::{Deck, FieldFormat, LoadedDeck, ReadOptions, write_deck};
use wingdiv_core::{Displacements, MassKind, SolveOptions, Structure, registry};
use wingdiv_elements as _;
use wingdiv_plugins as _;

mod aero;
mod bench;
mod divergence;
mod output;
mod replay;
mod study;
mod thesis;

/// Static aeroelastic divergence of wings, above all forward-swept composite wings.
#[derive(Parser, Debug)]
#[command(name = "wingdiv", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// List the registered element types (and, later, aero models) with their settings.
    Plugins,
    /// Read a deck and print a summary: card counts, warnings, mass, AUTOSPC DOFs.
    Check(DeckArgs),
    /// Run the static subcases of a deck (SOL 101).
    Static(RunArgs),
    /// The lowest natural modes of a deck (SOL 103).
    Modes(ModesArgs),
    /// The thesis wing of BANNERMAN.md: its structure, flexibility and modes.
    Thesis(ThesisArgs),
    /// Rigid aerodynamics of a surface (study file [surface] or deck CAERO1/CAERO4) by one
    /// theory: CL_alpha, spanwise loading, centre of pressure.
    Aero(aero::AeroArgs),
    /// Read a deck and write it back (the model as wingdiv holds it) in small, large or free
    /// field.
    Write(WriteArgs),
    /// A parametric divergence study from a study file, or the built-in thesis study
    /// (the default command).
    Study(study::StudyArgs),
    /// Static divergence of a deck (SOL 144 DIVERG): every root of each request, with modes.
    /// Default aero model: strip-theory for CAERO4 panels, vortex-lattice for CAERO1.
    Divergence(divergence::DivergenceArgs),
    /// Rebuild a study's tables, figures and report from its MCAP recording (study.mcap).
    Replay(replay::ReplayArgs),
    /// The cost of the pipeline on a ladder of sizes: times, peak memory, BENCHMARKS.md.
    Bench(bench::BenchArgs),
}

#[derive(clap::Args, Debug)]
struct DeckArgs {
    /// The Nastran deck.
    deck: PathBuf,
    /// Unknown cards are errors.
    #[arg(long)]
    strict: bool,
}

#[derive(clap::Args, Debug)]
struct RunArgs {
    #[command(flatten)]
    deck: DeckArgs,
    /// Write the results as JSON here.
    #[arg(long)]
    json: Option<PathBuf>,
}

#[derive(clap::Args, Debug)]
struct ModesArgs {
    #[command(flatten)]
    run: RunArgs,
    /// Number of modes (default: the EIGRL ND of the METHOD, or 10).
    #[arg(long)]
    count: Option<usize>,
    /// Use consistent instead of lumped mass.
    #[arg(long)]
    consistent: bool,
}

#[derive(clap::Args, Debug)]
struct WriteArgs {
    #[command(flatten)]
    deck: DeckArgs,
    /// The deck to write.
    out: PathBuf,
    /// Field format: small (8 characters), large (16) or free (commas, exact reals).
    #[arg(long, default_value = "small")]
    format: String,
}

#[derive(clap::Args, Debug)]
struct ThesisArgs {
    /// Forward sweep in degrees.
    #[arg(long, default_value_t = 0.0)]
    sweep_deg: f64,
    /// Write the flexibility and modes as JSON here.
    #[arg(long)]
    json: Option<PathBuf>,
    /// Write the generated wing as a Nastran deck here (static, 12 unit-load subcases).
    #[arg(long)]
    export_bdf: Option<PathBuf>,
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command.unwrap_or(Command::Study(study::StudyArgs::default())) {
        Command::Plugins => plugins(),
        Command::Check(a) => check(&a),
        Command::Static(a) => run_static(&a),
        Command::Modes(a) => run_modes(&a),
        Command::Thesis(a) => thesis::run(a.sweep_deg, a.json.as_deref(), a.export_bdf.as_deref()),
        Command::Write(a) => write(&a),
        Command::Aero(a) => aero::run(&a),
        Command::Divergence(a) => divergence::run(&a),
        Command::Study(a) => study::run_study(&a),
        Command::Replay(a) => replay::run(&a),
        Command::Bench(a) => bench::run(&a),
    };
    if let Err(e) = result {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}

fn plugins() -> Result<()> {
    let types = registry::element_types().map_err(anyhow::Error::msg)?;
    println!("element types ({}):", types.len());
    for t in types {
        let props = if t.properties.is_empty() {
            "-".to_string()
        } else {
            t.properties.join(", ")
        };
        println!("  {:<8} properties: {:<14} {}", t.card, props, t.summary);
    }
    let models = wingdiv_aero::registry::plugins().map_err(anyhow::Error::msg)?;
    println!("aero models ({}):", models.len());
    for m in models {
        let info = (m.describe)();
        println!("  {:<16} {}", m.name, info.summary);
        for s in &info.settings {
            println!(
                "      {:<24} {:<10} default {:<10} {}",
                s.name, s.kind, s.default, s.doc
            );
        }
    }
    Ok(())
}

fn load(a: &DeckArgs) -> Result<LoadedDeck> {
    let deck = Deck::read(&a.deck).map_err(|e| anyhow::anyhow!("{e}"))?;
    let loaded = deck
        .into_model(ReadOptions { strict: a.strict })
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    for w in &loaded.warnings {
        eprintln!("warning: {w}");
    }
    Ok(loaded)
}

fn check(a: &DeckArgs) -> Result<()> {
    let l = load(a)?;
    let mut counts = std::collections::BTreeMap::<&str, usize>::new();
    for c in &l.deck.cards {
        *counts.entry(c.name.as_str()).or_default() += 1;
    }
    println!("{}: {} cards", a.deck.display(), l.deck.cards.len());
    for (k, v) in &counts {
        println!("  {k:<8} {v}");
    }
    let sub = l.deck.case.effective_subcases();
    let spc = sub.first().and_then(|s| s.1.spc);
    let mpc = sub.first().and_then(|s| s.1.mpc);
    let suport = output::suport_dofs(&l)?;
    let s = Structure::new(
        &l.model,
        &SolveOptions {
            spc_set: spc,
            mpc_set: mpc,
            reference_dofs: suport.clone(),
            ..SolveOptions::from_params(&l.model)
        },
    )?;
    println!(
        "nodes {}, elements {}, solver DOFs {}",
        l.model.nodes.len(),
        s.elements.len(),
        s.n_f()
    );
    if !suport.is_empty() {
        println!(
            "SUPORT reference DOFs held for the check{}",
            output::dof_list(&suport, 12)
        );
    }
    output::print_mass(&s);
    println!(
        "AUTOSPC constrained {} DOFs{}",
        s.autospc.len(),
        output::dof_list(&s.autospc, 12)
    );
    Ok(())
}

fn field_format(name: &str) -> Result<FieldFormat> {
    match name {
        "small" => Ok(FieldFormat::Small),
        "large" => Ok(FieldFormat::Large),
        "free" => Ok(FieldFormat::Free),
        o => bail!("--format {o}: expected small, large or free"),
    }
}

fn write(a: &WriteArgs) -> Result<()> {
    let format = field_format(&a.format)?;
    let l = load(&a.deck)?;
    let exec: Vec<String> = l.deck.executive.iter().map(|(t, _)| t.clone()).collect();
    output::write_atomic_with(&a.out, |w| Ok(write_deck(&exec, &l.deck.case, &l.model, format, w)?))?;
    eprintln!("wrote {}", a.out.display());
    Ok(())
}

fn run_static(a: &RunArgs) -> Result<()> {
    let l = load(&a.deck)?;
    let results = solve_subcases(&l)?;
    match a.json.as_deref() {
        Some(p) => output::write_atomic_with(p, |w| output::write_static_json(w, &results)),
        None => {
            for (id, u) in &results {
                println!("subcase {id}");
                output::print_displacements(u);
            }
            Ok(())
        }
    }
}

/// Solve the static subcases, factoring once per distinct (SPC, MPC) pair.
fn solve_subcases(l: &LoadedDeck) -> Result<Vec<(u32, Displacements)>> {
    let subcases = l.deck.case.effective_subcases();
    let mut results: Vec<Option<Displacements>> = vec![None; subcases.len()];
    let mut groups: std::collections::BTreeMap<(Option<u32>, Option<u32>), Vec<usize>> = Default::default();
    for (k, (_, r)) in subcases.iter().enumerate() {
        groups.entry((r.spc, r.mpc)).or_default().push(k);
    }
    for ((spc, mpc), members) in groups {
        let s = Structure::new(
            &l.model,
            &SolveOptions {
                spc_set: spc,
                mpc_set: mpc,
                ..SolveOptions::from_params(&l.model)
            },
        )
        .with_context(|| format!("subcase {}", subcases[members[0]].0))?;
        if !s.autospc.is_empty() {
            eprintln!(
                "AUTOSPC constrained {} DOFs{}",
                s.autospc.len(),
                output::dof_list(&s.autospc, 8)
            );
        }
        let mut loads = Vec::new();
        for &k in &members {
            let (id, r) = &subcases[k];
            let Some(set) = r.load else {
                bail!("subcase {id} has no LOAD = request")
            };
            loads.push(s.load_vector(set).with_context(|| format!("subcase {id}"))?);
        }
        for (k, u) in members.iter().zip(s.solve_loads(&loads)) {
            results[*k] = Some(u);
        }
    }
    Ok(subcases
        .iter()
        .zip(results)
        .filter_map(|((id, _), u)| u.map(|u| (*id, u)))
        .collect())
}

fn run_modes(a: &ModesArgs) -> Result<()> {
    let l = load(&a.run.deck)?;
    let sub = l.deck.case.effective_subcases();
    let (_, r) = sub.first().context("no subcase")?;
    let s = Structure::new(
        &l.model,
        &SolveOptions {
            spc_set: r.spc,
            mpc_set: r.mpc,
            ..SolveOptions::from_params(&l.model)
        },
    )?;
    let count = a.count.or_else(|| output::eigrl_nd(&l, r.method)).unwrap_or(10);
    let kind = if a.consistent {
        MassKind::Consistent
    } else {
        MassKind::Lumped
    };
    let modes = s.modes(count, kind)?;
    print_or_write(a.run.json.as_deref(), &output::modes_json(&modes), || {
        for (i, f) in modes.frequencies_hz.iter().enumerate() {
            println!("mode {:>3}  {:>14.6} Hz  residual {:.1e}", i + 1, f, modes.residuals[i]);
        }
    })
}

fn print_or_write(path: Option<&Path>, json: &serde_json::Value, print: impl FnOnce()) -> Result<()> {
    match path {
        Some(p) => output::write_atomic(p, &serde_json::to_string_pretty(json)?),
        None => {
            print();
            Ok(())
        }
    }
}

/// Keep the type in scope for the output module's signatures.
#[allow(dead_code)]
fn _types(_: &Displacements) {}
