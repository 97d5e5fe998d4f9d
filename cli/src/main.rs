//! `wingdiv`: static aeroelastic divergence of wings. A thin clap front: each command parses
//! its arguments, calls the libraries (`wingdiv_study::jobs`, `wingdiv_study::session`,
//! `wingdiv_study::bench`) and prints. The process environment is read here only:
//! `WINGDIV_TIMING` (stage timings), `WINGDIV_MEMORY_LIMIT` (memory budget) and
//! `WINGDIV_EIGEN` (`dense`, `krylov` or `auto`: the divergence eigensolver).

use anyhow::Result;
use clap::{Parser, Subcommand};
use wingdiv_elements as _;
use wingdiv_plugins as _;

mod aero;
mod bench;
mod deck;
mod divergence;
mod flutter;
mod optimize;
mod print;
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
    /// List the registered element types and aero models with their settings.
    Plugins,
    /// Read a deck and print a summary: card counts, warnings, mass, AUTOSPC DOFs.
    Check(deck::DeckArgs),
    /// Run the static subcases of a deck (SOL 101).
    Static(deck::RunArgs),
    /// The lowest natural modes of a deck (SOL 103).
    Modes(deck::ModesArgs),
    /// The thesis wing of BANNERMAN.md: its structure, flexibility and modes.
    Thesis(thesis::ThesisArgs),
    /// Rigid aerodynamics of a surface (study file [surface] or deck CAERO1/CAERO4) by one
    /// theory: CL_alpha, spanwise loading, centre of pressure.
    Aero(aero::AeroArgs),
    /// Read a deck and write it back (the model as wingdiv holds it) in small, large or free
    /// field.
    Write(deck::WriteArgs),
    /// A parametric divergence study from a study file, or the built-in thesis study
    /// (the default command).
    Study(study::StudyArgs),
    /// Static divergence of a deck (SOL 144 DIVERG): every root of each request, with modes.
    /// Default aero model: strip-theory for CAERO4 panels, vortex-lattice for CAERO1.
    Divergence(divergence::DivergenceArgs),
    /// Flutter of a deck (SOL 145 FMETHOD): PK, PKNL, K or KE on the natural modes and the
    /// doublet lattice; the V-g-f rows of each mode and the flutter and divergence crossings.
    Flutter(flutter::FlutterArgs),
    /// The layup that maximises the divergence speed (the study file's [optimize] table):
    /// SLSQP with the analytic sensitivities; optimum.json, history.csv, convergence figures.
    Optimize(optimize::OptimizeArgs),
    /// Rebuild a study's tables, figures and report from its MCAP recording (study.mcap).
    Replay(replay::ReplayArgs),
    /// The cost of the pipeline on a ladder of sizes: times, peak memory, BENCHMARKS.md.
    Bench(bench::BenchArgs),
}

/// The divergence eigensolver `WINGDIV_EIGEN` asks for (`auto` when unset).
fn eigen_from_env() -> Result<wingdiv_aero::divergence::EigenMethod> {
    match std::env::var("WINGDIV_EIGEN") {
        Err(_) => Ok(Default::default()),
        Ok(name) => wingdiv_aero::divergence::EigenMethod::from_name(&name)
            .ok_or_else(|| anyhow::anyhow!("WINGDIV_EIGEN={name}: expected dense, krylov or auto")),
    }
}

/// Settings the process environment gives the libraries.
fn configure() {
    wingdiv_core::timing::enable(std::env::var_os("WINGDIV_TIMING").is_some());
    match wingdiv_core::memory::limit_from_env() {
        Ok(limit) => wingdiv_core::memory::set_limit(limit),
        Err(e) => eprintln!("warning: {e}; the memory available is used instead"),
    }
}

/// A closed pipe on standard output (`wingdiv ... | head`) ends the process quietly, as a
/// Unix tool does (status 141, SIGPIPE's), instead of a panic: Rust ignores SIGPIPE, so
/// `println!` fails with "Broken pipe"; every other panic keeps the default report.
fn quiet_broken_pipe() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let p = info.payload();
        let message = p
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| p.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if message.contains("Broken pipe") {
            std::process::exit(141);
        }
        default(info);
    }));
}

fn main() {
    quiet_broken_pipe();
    configure();
    let cli = Cli::parse();
    let result = match cli.command.unwrap_or(Command::Study(study::StudyArgs::default())) {
        Command::Plugins => deck::plugins(),
        Command::Check(a) => deck::check(&a),
        Command::Static(a) => deck::run_static(&a),
        Command::Modes(a) => deck::run_modes(&a),
        Command::Thesis(a) => thesis::run(&a),
        Command::Write(a) => deck::write(&a),
        Command::Aero(a) => aero::run(&a),
        Command::Divergence(a) => divergence::run(&a),
        Command::Flutter(a) => flutter::run(&a),
        Command::Study(a) => study::run(&a),
        Command::Optimize(a) => optimize::run(&a),
        Command::Replay(a) => replay::run(&a),
        Command::Bench(a) => bench::run(&a),
    };
    if let Err(e) = result {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}
