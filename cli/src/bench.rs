//! `wingdiv bench`: the cost of the pipeline on a ladder of sizes (`wingdiv_study::bench`).

use anyhow::{Context, Result};
use std::path::PathBuf;
use wingdiv_core::generate::bannerman::SkinElement;
use wingdiv_study::bench;

/// `wingdiv bench` arguments.
#[derive(clap::Args, Debug, Clone)]
pub struct BenchArgs {
    /// A short ladder (seconds): structure r = 4, 8, 16; lattices up to 936 boxes.
    #[arg(long)]
    quick: bool,
    /// Largest structure (DOFs) of the ladder.
    #[arg(long, default_value_t = 1_100_000)]
    max_dofs: usize,
    /// Largest lattice (boxes) of the ladder.
    #[arg(long, default_value_t = 10_000)]
    max_boxes: usize,
    /// Directory for bench.json and the figure.
    #[arg(long, default_value = "tools/bench")]
    out: PathBuf,
    /// The Markdown report to regenerate (empty: none).
    #[arg(long, default_value = "BENCHMARKS.md")]
    markdown: PathBuf,
    /// Write a refined thesis wing as a static deck here (one unit-load subcase per load
    /// point, R3 constrained explicitly for NASTRAN-95) and exit; with --level, --n-spars, --skin-element, --skin, --sweep-deg.
    #[arg(long)]
    export_bdf: Option<PathBuf>,
    /// Refinement r (span_subdiv = chord_subdiv = r) of --export-bdf or --child.
    #[arg(long, default_value_t = 1)]
    level: u32,
    /// Number of spars of --export-bdf.
    #[arg(long, default_value_t = 2)]
    n_spars: u32,
    /// Skin element of --export-bdf: cquad4 or cquad2.
    #[arg(long, default_value = "cquad4")]
    skin_element: String,
    /// Skin of --export-bdf: aluminum or case1-thetaDEG (10 plies at theta).
    #[arg(long, default_value = "aluminum")]
    skin: String,
    /// Forward sweep of --export-bdf (deg).
    #[arg(long, default_value_t = bench::SWEEP_DEG)]
    sweep_deg: f64,
    /// Run one stage only and merge it into `--out`/bench.json: `dlm` (the doublet-lattice
    /// influence matrix and LU against PanelAero and NASTRAN-95, about a minute) or `flutter`
    /// (a 118,572-DOF wing box, 2,040 boxes, 20 modes, 8 k, 50 velocities: input to flutter
    /// speed; `--quick`: a small wing) or `gradient` (dq_D in 100 parameters on a 98,892-DOF
    /// wing against one analysis; `--quick`: 10 on a small wing).
    #[arg(long, value_parser = ["dlm", "flutter", "gradient"])]
    only: Option<String>,
    /// Rebuild the figure and the Markdown from `--out`/bench.json and the comparison JSON
    /// (no run).
    #[arg(long)]
    report_only: bool,
    /// Internal: run one size and print its JSON line.
    #[arg(long, hide = true)]
    child: bool,
    /// Internal (--child): span rows per strip.
    #[arg(long, hide = true, default_value_t = 1)]
    row_step: u32,
    /// Internal (--child): chord columns per box.
    #[arg(long, hide = true, default_value_t = 1)]
    col_step: u32,
    /// Internal (--child): also form G C D^T and Q (flexibility stage, dense eigen check).
    #[arg(long, hide = true)]
    formed: bool,
}

/// Run the benchmark (or one of its internal modes).
pub fn run(a: &BenchArgs) -> Result<()> {
    if let Some(p) = &a.export_bdf {
        let o = bench::ExportOptions {
            level: a.level,
            n_spars: a.n_spars,
            skin_element: SkinElement::parse(&a.skin_element)
                .with_context(|| format!("--skin-element {}: expected cquad4 or cquad2", a.skin_element))?,
            skin: a.skin.clone(),
            sweep_deg: a.sweep_deg,
        };
        let (grids, elements) = bench::export_deck(&o, p)?;
        eprintln!("wrote {} ({grids} grids, {elements} elements)", p.display());
        return Ok(());
    }
    if a.child {
        let v = bench::run_size(a.level, a.row_step, a.col_step, a.formed)?;
        println!("{}", serde_json::to_string(&v)?);
        return Ok(());
    }
    let report = if a.report_only {
        bench::read_report(&a.out)?
    } else if a.only.as_deref() == Some("flutter") {
        bench::run_flutter_only(&a.out, a.quick, &mut |l| eprintln!("{l}"))?
    } else if a.only.as_deref() == Some("gradient") {
        bench::run_gradient_only(&a.out, a.quick, &mut |l| eprintln!("{l}"))?
    } else if a.only.is_some() {
        bench::run_dlm_only(&a.out, a.quick, &mut |l| eprintln!("{l}"))?
    } else {
        let exe = std::env::current_exe().context("the path of this executable")?;
        let o = bench::LadderOptions {
            quick: a.quick,
            max_dofs: a.max_dofs,
            max_boxes: a.max_boxes,
        };
        let mut r = bench::run_ladder(&exe, &o, bench::read_comparisons(&a.out), &mut |l| eprintln!("{l}"))?;
        r.dlm_yardsticks = bench::dlm::read_yardsticks(&a.out);
        r
    };
    let markdown = (!a.markdown.as_os_str().is_empty()).then_some(a.markdown.as_path());
    for f in bench::write_outputs(&report, &a.out, markdown)? {
        eprintln!("wrote {}", f.display());
    }
    Ok(())
}
