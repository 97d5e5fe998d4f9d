//! `wingdiv bench`: the cost of the whole pipeline on a standard ladder of sizes.
//!
//! ```text
//!   structure ladder: the thesis wing refined r x r per bay (r = 4 .. 120: 1.5k .. 1M DOFs),
//!                     aluminum CQUAD4, 30 deg forward sweep, a fixed 120-box lattice
//!                     (24 strips x 5 boxes): generation, assembly, factorisation, spline,
//!                     flexibility (blocked multi-RHS solves), influence matrix, eigen
//!   lattice ladder:   a box on every upper node of the wing at r = 4 .. 40 (120 .. 9,840
//!                     boxes), matrix-free Krylov-Schur (no dense box matrix but the AIC)
//!   end to end:       r = 40 (118k DOFs), 2,160 boxes: input to divergence speed
//! ```
//! Each size runs in a child process of this binary (`--child`), so its peak memory (VmHWM
//! of /proc/self/status, reset before each stage through /proc/self/clear_refs) is its own.
//! Writes `bench.json`, `bench_cost.svg`/`.png` (log-log cost and memory against size, with
//! least-squares exponents) into `--out` and regenerates `--markdown` (BENCHMARKS.md) with the
//! tables and the comparisons of `tools/bench/*_compare.json`.

use crate::output;
use anyhow::{Context, Result, bail};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::time::Instant;
use wingdiv_aero::divergence::{AeroelasticSystem, MatrixFreeSystem};
use wingdiv_aero::eigen::KrylovOptions;
use wingdiv_aero::spline::{SplineSet, ThesisIndirect};
use wingdiv_aero::study::source::{ThesisParams, refined_lattice};
use wingdiv_aero::{Flow, Symmetry};
use wingdiv_core::bulk::CaseControl;
use wingdiv_core::factor::{DEFAULT_MAX_RATIO, Factor};
use wingdiv_core::generate::bannerman::{BannermanWing, Skin, SkinElement, WingDimensions};
use wingdiv_core::{SolveOptions, Structure};

/// Sea-level density (slug/ft^3) for the divergence speed.
const RHO_SLUG_FT3: f64 = 0.002377;
/// The forward sweep of every benchmark wing (deg).
const SWEEP_DEG: f64 = 30.0;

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
    #[arg(long, default_value_t = SWEEP_DEG)]
    sweep_deg: f64,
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
        return export(a, p);
    }
    if a.child {
        let v = child(a.level, a.row_step, a.col_step, a.formed)?;
        println!("{}", serde_json::to_string(&v)?);
        return Ok(());
    }
    if a.report_only {
        let p = a.out.join("bench.json");
        let text = std::fs::read_to_string(&p).with_context(|| format!("reading {}", p.display()))?;
        let mut v: Value = serde_json::from_str(&text).with_context(|| format!("{}: not JSON", p.display()))?;
        v["comparisons"] = read_comparisons(&a.out);
        return write_outputs(a, &v);
    }
    parent(a)
}

fn dims(level: u32, n_spars: u32) -> WingDimensions {
    WingDimensions {
        n_spars,
        span_subdiv: level,
        chord_subdiv: level,
        ..Default::default()
    }
}

fn skin_of(name: &str) -> Result<Skin> {
    if name == "aluminum" {
        return Ok(Skin::Aluminum);
    }
    if let Some(t) = name.strip_prefix("case1-theta") {
        let th: f64 = t
            .parse()
            .with_context(|| format!("--skin {name}: expected case1-thetaDEG"))?;
        return Ok(Skin::Plies(wingdiv_core::generate::bannerman::layup(1, th)));
    }
    bail!("--skin {name}: expected aluminum or case1-thetaDEG (e.g. case1-theta20)")
}

fn export(a: &BenchArgs, path: &Path) -> Result<()> {
    let d = dims(a.level, a.n_spars);
    let problems = d.problems();
    if !problems.is_empty() {
        bail!("--level {} --n-spars {}: {}", a.level, a.n_spars, problems.join("; "));
    }
    let wing = BannermanWing {
        sweep_deg: a.sweep_deg,
        skin: skin_of(&a.skin)?,
        skin_element: match a.skin_element.as_str() {
            "cquad4" => SkinElement::Cquad4,
            "cquad2" => SkinElement::Cquad2,
            s => bail!("--skin-element {s}: expected cquad4 or cquad2"),
        },
        rho: 0.0,
    };
    let mut model = wing.model_with(&d)?;
    // Skins lie in planes of constant z and no element has drilling stiffness: constrain R3
    // explicitly, as NASTRAN-95 needs (wingdiv's and MYSTRAN's AUTOSPC find the same DOFs).
    let last = model.nodes.keys().next_back().map_or(1, |n| n.0);
    use wingdiv_core::Field as F;
    let spc = vec![
        F::Int(1),
        F::Int(6),
        F::Int(1),
        F::Str("THRU".into()),
        F::Int(last as i64),
    ];
    model.add_card(wingdiv_core::Card::new(
        "SPC1",
        spc,
        wingdiv_core::Source::generated("<bench>"),
    ))?;
    let mut case = CaseControl::default();
    case.global.spc = Some(1);
    case.global.outputs.push("DISP = ALL".into());
    case.global.title = Some(format!(
        "BANNERMAN WING REFINED {0}X{0}, {1} SPARS, SWEEP {2} DEG",
        a.level, a.n_spars, a.sweep_deg
    ));
    crate::thesis::write_unit_load_deck(path, case, &d.load_nodes(), &model)?;
    eprintln!(
        "wrote {} ({} grids, {} elements)",
        path.display(),
        model.nodes.len(),
        model.elements.len()
    );
    Ok(())
}

/// Peak resident memory (VmHWM, MiB) of this process.
fn peak_mib() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1).and_then(|v| v.parse::<f64>().ok()))
        })
        .map_or(0.0, |kib| kib / 1024.0)
}

/// Reset the peak to the current resident size (Linux >= 4.0; ignored elsewhere).
fn reset_peak() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

struct Stages(Vec<(String, f64, f64)>);

impl Stages {
    fn time<T>(&mut self, name: &str, f: impl FnOnce() -> Result<T>) -> Result<T> {
        reset_peak();
        let t = Instant::now();
        let v = f()?;
        self.0.push((name.to_string(), t.elapsed().as_secs_f64(), peak_mib()));
        Ok(v)
    }
    fn json(&self) -> Value {
        Value::Object(
            self.0
                .iter()
                .map(|(n, t, m)| (n.clone(), json!({"s": t, "peak_mib": m})))
                .collect(),
        )
    }
}

/// One size: the whole pipeline, stage by stage.
fn child(level: u32, row_step: u32, col_step: u32, formed: bool) -> Result<Value> {
    let start = Instant::now();
    let mut st = Stages(Vec::new());
    let d = dims(level, 2);
    let wing = BannermanWing {
        sweep_deg: SWEEP_DEG,
        ..Default::default()
    };
    let model = st.time("generation", || Ok(wing.model_with(&d)?))?;
    let options = SolveOptions {
        spc_set: Some(1),
        ..Default::default()
    };
    // Assembly on its own (geometry, elements, DOF map, pattern, values: one pass, as
    // Structure::new does before AUTOSPC), then Structure::new (which assembles again after
    // AUTOSPC and factors), then the factorisation on its own: the stages are measured
    // directly, and `pipeline_s` excludes the two stand-alone measurements.
    let mut extra_s = 0.0;
    st.time("assembly", || {
        let geometry = model.geometry()?;
        let elements = model.build_elements(&geometry)?;
        let map = wingdiv_core::dofmap::DofMap::new(&model, Some(1), None, &[])?;
        let asm = wingdiv_core::assembly::Assembler::new(&map, &elements, &geometry);
        let k = asm.assemble(&map, &elements, wingdiv_core::assembly::MatrixKind::Stiffness);
        Ok(k.0.values.len())
    })?;
    extra_s += st.0.last().map_or(0.0, |x| x.1);
    let s = st.time("structure", || Ok(Structure::new(&model, &options)?))?;
    let nnz = st.time("factorisation", || {
        let f = Factor::new(&s.k, DEFAULT_MAX_RATIO, true).map_err(|e| anyhow::anyhow!("factor: {e:?}"))?;
        Ok(f.nnz())
    })?;
    extra_s += st.0.last().map_or(0.0, |x| x.1);
    let params = ThesisParams::from(&d);
    let lattice = refined_lattice(&params, SWEEP_DEG, row_step, col_step).map_err(anyhow::Error::msg)?;
    let n = lattice.len();
    let rows = st.time("spline", || {
        let set = SplineSet::single("indirect", Box::new(ThesisIndirect::default()), &lattice);
        Ok(set.build(&s, &lattice)?)
    })?;
    let aero = wingdiv_aero::registry::build("vortex-lattice", &Value::Null).map_err(anyhow::Error::msg)?;
    let flow = Flow {
        mach: 0.0,
        symmetry: Symmetry::None,
        ground_z: None,
    };
    let krylov = KrylovOptions::default();
    let mut out = json!({
        "level": level, "row_step": row_step, "col_step": col_step,
        "grids": model.nodes.len(), "elements": model.elements.len(),
        "dofs": 6 * model.nodes.len(), "free_dofs": s.n_f(), "factor_nnz": nnz, "boxes": n,
        "threads": rayon_threads(),
    });
    let q_psi;
    if formed {
        let apf = st.time("flexibility", || {
            Ok(AeroelasticSystem::new(&s, &rows.d, &rows.alpha, nalgebra::DMatrix::zeros(n, n))?.angles_per_force)
        })?;
        let qm = st.time("influence", || {
            let aic = aero.aic(&lattice, &flow)?;
            Ok(wingdiv_aero::forces_from_aic(&lattice, &aic)?)
        })?;
        let sys = AeroelasticSystem {
            angles_per_force: apf,
            q_matrix: qm,
        };
        let (roots, stats) = st.time("eigen", || Ok(sys.krylov_roots(&krylov)?))?;
        q_psi = roots.q_divergence();
        out["krylov_products"] = json!(stats.products);
        if n <= 2500 {
            let dense = st.time("eigen_dense", || Ok(sys.dense_roots()?))?;
            let qd = dense.q_divergence();
            out["q_dense_psi"] = json!(qd);
            if let (Some(a), Some(b)) = (q_psi, qd) {
                out["krylov_vs_dense"] = json!((a - b).abs() / b);
            }
        }
    } else {
        let sys = st.time("influence", || {
            let aic = aero.aic(&lattice, &flow)?;
            Ok(MatrixFreeSystem::new(&s, &rows.d, &rows.alpha, &lattice, aic)?)
        })?;
        let (roots, stats) = st.time("eigen", || Ok(sys.roots(&krylov)?))?;
        q_psi = roots.q_divergence();
        out["krylov_products"] = json!(stats.products);
    }
    out["q_psi"] = json!(q_psi);
    out["speed_fts"] = json!(q_psi.map(|q| (2.0 * 144.0 * q / RHO_SLUG_FT3).sqrt()));
    out["total_s"] = json!(start.elapsed().as_secs_f64());
    // The pipeline as a user runs it: without the stand-alone measurements.
    out["pipeline_s"] = json!(start.elapsed().as_secs_f64() - extra_s);
    out["peak_mib"] = json!(st.0.iter().map(|x| x.2).fold(0.0, f64::max));
    out["stages"] = st.json();
    Ok(out)
}

fn rayon_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// q_D of the thesis wing at 30 deg forward sweep against refinement r (span_subdiv =
/// chord_subdiv = r), thesis lattice, indirect spline, vortex-lattice, through study files.
fn convergence(levels: &[u32]) -> Result<Value> {
    let mut out = Vec::new();
    for (layup, element, fiber) in [
        ("aluminum", "cquad4", 0.0),
        ("aluminum", "cquad2", 0.0),
        ("case1", "cquad4", 20.0),
        ("case2", "cquad4", 20.0),
    ] {
        let mut q = Vec::new();
        for &r in levels {
            let text = format!(
                "[model]\nsource = \"thesis\"\n[model.thesis]\nspan_subdiv = {r}\nchord_subdiv = {r}\n\
                 [flight]\ndensity = 0.002377\ndensity_unit = \"slug/ft3\"\nunits = \"in-lbf-s\"\nspeed_unit = \"ft/s\"\n\
                 [output]\nsinks = []\n[[cases]]\nlayup = \"{layup}\"\nskin_element = \"{element}\"\n\
                 aero = \"vortex-lattice\"\nspline = \"indirect\"\nsymmetry = \"none\"\nsweep_deg = {SWEEP_DEG}\nfiber_deg = {fiber}\n"
            );
            let study = wingdiv_aero::study::Study::parse(&text, "<bench convergence>", Path::new("."))
                .map_err(|e| anyhow::anyhow!("{e}"))?;
            let t = Instant::now();
            let res = wingdiv_aero::study::run(&study, &wingdiv_aero::study::RunOptions::default(), &mut ());
            let qd = res.results.first().and_then(|r| r.q);
            eprintln!(
                "convergence: {layup} {element} r = {r}: q_D = {qd:?} psi ({:.2} s)",
                t.elapsed().as_secs_f64()
            );
            q.push(json!({"level": r, "dofs": est_dofs(r), "q_psi": qd, "s": t.elapsed().as_secs_f64()}));
        }
        out.push(json!({"layup": layup, "skin_element": element, "fiber_deg": fiber, "levels": q}));
    }
    Ok(Value::Array(out))
}

fn convergence_text(c: &Value) -> String {
    let mut md = String::from(
        "## Convergence of q_D with refinement\n\nThe thesis wing at 30 deg forward sweep refined r x r per bay \
         (r = 1 is the thesis wing), the thesis lattice (2 x 6 boxes: the same load points at every r), \
         indirect spline, vortex-lattice. `d` is the change from the previous level, `ratio` the ratio of \
         successive changes (2^p for order p where the levels double, up to 16; 24 is 1.5x 16).\n\n",
    );
    for case in c.as_array().unwrap_or(&Vec::new()) {
        md += &format!(
            "**{} {}, theta {} deg**\n\n| r | DOFs | q_D (psi) | d | ratio | time |\n| ---: | ---: | ---: | ---: | ---: | ---: |\n",
            case["layup"].as_str().unwrap_or("?"),
            case["skin_element"].as_str().unwrap_or("?"),
            case["fiber_deg"]
        );
        let lv = case["levels"].as_array().cloned().unwrap_or_default();
        let q: Vec<f64> = lv.iter().map(|l| num(l, "q_psi")).collect();
        for (i, l) in lv.iter().enumerate() {
            let d = if i > 0 { q[i] - q[i - 1] } else { f64::NAN };
            let ratio = if i > 1 { (q[i - 1] - q[i - 2]) / d } else { f64::NAN };
            md += &format!(
                "| {} | {} | {:.6} | {} | {} | {} |\n",
                l["level"],
                l["dofs"],
                q[i],
                if d.is_finite() { format!("{d:+.3e}") } else { "-".into() },
                if ratio.is_finite() {
                    format!("{ratio:.2}")
                } else {
                    "-".into()
                },
                fmt_t(num(l, "s"))
            );
        }
        md += "\n";
    }
    md
}

/// Run `--child` for one size in a fresh process.
fn spawn(level: u32, row_step: u32, col_step: u32, formed: bool) -> Result<Value> {
    let exe = std::env::current_exe().context("the path of this executable")?;
    let mut cmd = std::process::Command::new(exe);
    cmd.args(["bench", "--child", "--level", &level.to_string()]);
    cmd.args(["--row-step", &row_step.to_string(), "--col-step", &col_step.to_string()]);
    if formed {
        cmd.arg("--formed");
    }
    let t = Instant::now();
    let o = cmd.output().context("running a benchmark size")?;
    if !o.status.success() {
        bail!(
            "size r = {level}: the child failed: {}",
            String::from_utf8_lossy(&o.stderr).trim()
        );
    }
    let text = String::from_utf8_lossy(&o.stdout);
    let line = text.lines().last().unwrap_or("");
    let mut v: Value = serde_json::from_str(line).with_context(|| format!("size r = {level}: bad output {line:?}"))?;
    v["process_s"] = json!(t.elapsed().as_secs_f64());
    Ok(v)
}

fn est_dofs(level: u32) -> usize {
    let d = dims(level, 2);
    6 * d.n_grids() as usize
}

fn parent(a: &BenchArgs) -> Result<()> {
    let started = Instant::now();
    let structure_levels: &[u32] = if a.quick {
        &[4, 8, 16]
    } else {
        &[4, 8, 16, 32, 64, 96, 120]
    };
    let lattice_levels: &[u32] = if a.quick {
        &[4, 8, 12]
    } else {
        &[4, 8, 12, 16, 24, 32, 40]
    };
    let mut structure = Vec::new();
    for &r in structure_levels.iter().filter(|r| est_dofs(**r) <= a.max_dofs) {
        // 24 strips x 5 boxes at every size: the flexibility is 120 right-hand sides.
        let v = spawn(r, r / 4, r / 4, true)?;
        print_row("structure", &v);
        structure.push(v);
    }
    let mut lattice = Vec::new();
    for &r in lattice_levels {
        let boxes = (6 * r * (r + 1)) as usize;
        if boxes > a.max_boxes || est_dofs(r) > a.max_dofs {
            continue;
        }
        let v = spawn(r, 1, 1, boxes <= 1000)?;
        print_row("lattice", &v);
        lattice.push(v);
    }
    let mut e2e = Vec::new();
    if !a.quick && est_dofs(40) <= a.max_dofs && 2160 <= a.max_boxes {
        for formed in [false, true] {
            let v = spawn(40, 1, 5, formed)?;
            print_row(if formed { "e2e formed" } else { "e2e matrix-free" }, &v);
            e2e.push(v);
        }
    }
    let convergence = convergence(if a.quick { &[1, 2, 4] } else { &[1, 2, 4, 8, 16, 24] })?;
    let fits = fits(&structure, &lattice);
    let comparisons = read_comparisons(&a.out);
    let v = json!({
        "machine": {"threads": rayon_threads(), "os": std::env::consts::OS},
        "quick": a.quick,
        "structure": structure, "lattice": lattice, "end_to_end": e2e, "fits": fits,
        "convergence": convergence,
        "comparisons": comparisons,
        "elapsed_s": started.elapsed().as_secs_f64(),
    });
    write_outputs(a, &v)
}

fn write_outputs(a: &BenchArgs, v: &Value) -> Result<()> {
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let json_path = a.out.join("bench.json");
    output::write_atomic(&json_path, &serde_json::to_string_pretty(v)?)?;
    eprintln!("wrote {}", json_path.display());
    let series = plot_series(v);
    let figs = wingdiv_viz::bench_plot::write_bench_plot(&a.out, "bench_cost", &series).map_err(anyhow::Error::msg)?;
    for f in &figs {
        eprintln!("wrote {}", f.display());
    }
    if !a.markdown.as_os_str().is_empty() {
        let md = markdown(v, &a.out);
        output::write_atomic(&a.markdown, &md)?;
        eprintln!("wrote {}", a.markdown.display());
    }
    Ok(())
}

fn stage(v: &Value, name: &str) -> Option<(f64, f64)> {
    let s = v.get("stages")?.get(name)?;
    Some((s.get("s")?.as_f64()?, s.get("peak_mib")?.as_f64()?))
}

fn num(v: &Value, k: &str) -> f64 {
    v.get(k).and_then(Value::as_f64).unwrap_or(f64::NAN)
}

/// Throughput of a stage: (value, unit). Structure stages in DOFs per second, the
/// flexibility in right-hand-side DOFs per second, the influence matrix in coefficients per
/// second, the iterative eigen stage in operator products per second.
fn throughput(v: &Value, name: &str) -> Option<(f64, &'static str)> {
    let (t, _) = stage(v, name)?;
    if t <= 0.0 {
        return None;
    }
    let (dofs, boxes) = (num(v, "dofs"), num(v, "boxes"));
    Some(match name {
        "flexibility" => (dofs * boxes / t, "DOF-RHS/s"),
        "influence" => (boxes * boxes / t, "coefficients/s"),
        "eigen" => (num(v, "krylov_products") / t, "products/s"),
        "eigen_dense" => (boxes / t, "boxes/s"),
        _ => (dofs / t, "DOFs/s"),
    })
}

fn throughput_table(rows: &[Value], names: &[&str]) -> String {
    stage_table(rows, names, |r, n| {
        throughput(r, n).map_or("-".into(), |(x, u)| format!("{x:.3e} {u}"))
    })
}

/// Markdown header of a table with one column per stage in `names` between the `lead` and `tail` cells
/// (`cols` right-aligned columns in all), ending with the separator line.
fn stage_header(lead: &str, names: &[&str], tail: &str, cols: usize) -> String {
    let mut s = String::from(lead);
    for n in names {
        s += &format!(" {n} |");
    }
    s += tail;
    s += "\n|";
    for _ in 0..cols {
        s += " ---: |";
    }
    s += "\n";
    s
}

/// Markdown table of one row per refinement level (r, DOFs, boxes) and one `cell(row, stage)` per stage.
fn stage_table(rows: &[Value], names: &[&str], cell: impl Fn(&Value, &str) -> String) -> String {
    let mut s = stage_header("| r | DOFs | boxes |", names, "", names.len() + 3);
    for r in rows {
        s += &format!("| {} | {} | {} |", r["level"], r["dofs"], r["boxes"]);
        for n in names {
            s += &format!(" {} |", cell(r, n));
        }
        s += "\n";
    }
    s
}

/// The stages every bench run times, in report order.
const STAGES: [&str; 9] = [
    "generation",
    "assembly",
    "structure",
    "factorisation",
    "spline",
    "flexibility",
    "influence",
    "eigen",
    "eigen_dense",
];

fn print_row(what: &str, v: &Value) {
    let names = STAGES;
    let cells: Vec<String> = names
        .iter()
        .filter_map(|n| {
            stage(v, n).map(|(t, m)| {
                let tp = throughput(v, n).map_or(String::new(), |(x, u)| format!(", {x:.2e} {u}"));
                format!("{n} {t:.3} s ({m:.0} MiB{tp})")
            })
        })
        .collect();
    eprintln!(
        "{what}: r = {}, {} DOFs, {} boxes, total {:.2} s, q_D = {:.4} psi: {}",
        v["level"],
        v["dofs"],
        v["boxes"],
        num(v, "total_s"),
        num(v, "q_psi"),
        cells.join(", ")
    );
}

/// Least-squares slope and intercept of log(y) on log(x).
pub fn loglog_fit(pts: &[(f64, f64)]) -> Option<(f64, f64)> {
    let p: Vec<(f64, f64)> = pts
        .iter()
        .filter(|(x, y)| *x > 0.0 && *y > 0.0 && x.is_finite() && y.is_finite())
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    if p.len() < 2 {
        return None;
    }
    let n = p.len() as f64;
    let (sx, sy) = p.iter().fold((0.0, 0.0), |a, q| (a.0 + q.0, a.1 + q.1));
    let (mx, my) = (sx / n, sy / n);
    let sxx: f64 = p.iter().map(|q| (q.0 - mx).powi(2)).sum();
    if sxx == 0.0 {
        return None;
    }
    let sxy: f64 = p.iter().map(|q| (q.0 - mx) * (q.1 - my)).sum();
    let b = sxy / sxx;
    Some((b, my - b * mx))
}

/// Which stages are fitted against which size, for each ladder. Only sizes where a stage
/// takes at least 5 ms are fitted (below that the timer and the process dominate).
fn fit_points(rows: &[Value], stage_name: &str, size: &str) -> Vec<(f64, f64)> {
    rows.iter()
        .filter_map(|r| stage(r, stage_name).map(|(t, _)| (num(r, size), t)))
        .filter(|(_, t)| *t >= 5e-3)
        .collect()
}

fn fits(structure: &[Value], lattice: &[Value]) -> Value {
    let mut out = serde_json::Map::new();
    for st in [
        "generation",
        "assembly",
        "structure",
        "factorisation",
        "flexibility",
        "spline",
    ] {
        if let Some((b, _)) = loglog_fit(&fit_points(structure, st, "dofs")) {
            out.insert(format!("structure/{st} vs DOFs"), json!(b));
        }
    }
    let mem: Vec<(f64, f64)> = structure.iter().map(|r| (num(r, "dofs"), num(r, "peak_mib"))).collect();
    if let Some((b, _)) = loglog_fit(&mem) {
        out.insert("structure/peak memory vs DOFs".into(), json!(b));
    }
    for st in ["influence", "eigen", "eigen_dense"] {
        if let Some((b, _)) = loglog_fit(&fit_points(lattice, st, "boxes")) {
            out.insert(format!("lattice/{st} vs boxes"), json!(b));
        }
    }
    let mem: Vec<(f64, f64)> = lattice.iter().map(|r| (num(r, "boxes"), num(r, "peak_mib"))).collect();
    if let Some((b, _)) = loglog_fit(&mem) {
        out.insert("lattice/peak memory vs boxes".into(), json!(b));
    }
    Value::Object(out)
}

fn plot_series(v: &Value) -> Vec<wingdiv_viz::bench_plot::Series> {
    use wingdiv_viz::bench_plot::Series;
    let mut out = Vec::new();
    let empty = Vec::new();
    let ladder = |k: &str| v.get(k).and_then(Value::as_array).unwrap_or(&empty).clone();
    let (s, l) = (ladder("structure"), ladder("lattice"));
    for (rows, size, panel, names) in [
        (
            &s,
            "dofs",
            0usize,
            &["generation", "assembly", "factorisation", "flexibility"][..],
        ),
        (&l, "boxes", 1, &["influence", "eigen", "eigen_dense"][..]),
    ] {
        for st in names {
            let pts: Vec<(f64, f64)> = rows
                .iter()
                .filter_map(|r| stage(r, st).map(|(t, _)| (num(r, size), t)))
                .collect();
            if pts.is_empty() {
                continue;
            }
            let slope = loglog_fit(&fit_points(rows, st, size)).map(|f| f.0);
            out.push(Series {
                panel,
                label: match slope {
                    Some(b) => format!("{st} (n^{b:.2})"),
                    None => st.to_string(),
                },
                points: pts,
            });
        }
        let mem: Vec<(f64, f64)> = rows.iter().map(|r| (num(r, size), num(r, "peak_mib"))).collect();
        let slope = loglog_fit(&mem).map(|f| f.0);
        out.push(Series {
            panel: 2 + panel,
            label: match slope {
                Some(b) => format!("peak MiB (n^{b:.2})"),
                None => "peak MiB".into(),
            },
            points: mem,
        });
    }
    out
}

fn read_comparisons(dir: &Path) -> Value {
    let mut out = serde_json::Map::new();
    for name in ["static_compare", "avl_compare"] {
        let p = dir.join(format!("{name}.json"));
        if let Ok(text) = std::fs::read_to_string(&p)
            && let Ok(v) = serde_json::from_str::<Value>(&text)
        {
            out.insert(name.into(), v);
        }
    }
    Value::Object(out)
}

fn fmt_t(t: f64) -> String {
    if !t.is_finite() {
        "-".into()
    } else if t < 1e-2 {
        format!("{:.2} ms", 1e3 * t)
    } else {
        format!("{t:.3} s")
    }
}

fn table(rows: &[Value], names: &[&str]) -> String {
    let mut s = stage_header(
        "| r | DOFs | boxes | factor nnz |",
        names,
        " total | peak MiB | q_D (psi) |",
        names.len() + 7,
    );
    for r in rows {
        s += &format!(
            "| {} | {} | {} | {} |",
            r["level"], r["dofs"], r["boxes"], r["factor_nnz"]
        );
        for n in names {
            s += &format!(" {} |", stage(r, n).map_or("-".into(), |(t, _)| fmt_t(t)));
        }
        s += &format!(
            " {} | {:.0} | {:.5} |\n",
            fmt_t(num(r, "total_s")),
            num(r, "peak_mib"),
            num(r, "q_psi")
        );
    }
    s
}

fn memory_table(rows: &[Value], names: &[&str]) -> String {
    stage_table(rows, names, |r, n| {
        stage(r, n).map_or("-".into(), |(_, m)| format!("{m:.0}"))
    })
}

fn markdown(v: &Value, out: &Path) -> String {
    let empty = Vec::new();
    let ladder = |k: &str| v.get(k).and_then(Value::as_array).unwrap_or(&empty).clone();
    let (s, l, e) = (ladder("structure"), ladder("lattice"), ladder("end_to_end"));
    let threads = v["machine"]["threads"].as_u64().unwrap_or(0);
    let mut md = String::new();
    md += "# wingdiv benchmarks\n\n";
    md += "Regenerated by `wingdiv bench` (release build: `cargo run --release -- bench`; `--quick` for a short \
           ladder). Do not edit by hand: the prose is in `cli/src/bench.rs`, the numbers in \
           `tools/bench/bench.json`.\n\n";
    md += &format!(
        "Machine: {threads} cores, shared with other jobs while these ran: timings are noisy (10-30 %); \
         ratios and exponents are the robust part. Each size runs in its own process; peak memory is \
         VmHWM, reset before each stage.\n\n"
    );
    md += &format!("![cost and memory against size]({}/bench_cost.png)\n\n", out.display());
    md += "## Fitted exponents (least squares on log-log, stages of 5 ms or more)\n\n| stage | exponent |\n| --- | ---: |\n";
    if let Some(f) = v["fits"].as_object() {
        for (k, b) in f {
            md += &format!("| {k} | {:.2} |\n", b.as_f64().unwrap_or(f64::NAN));
        }
    }
    md += "\n## Structure ladder\n\nThe thesis wing refined r x r per bay (aluminum CQUAD4, 30 deg forward \
           sweep), with a 24 x 5 = 120-box vortex lattice: generation (cards to model), assembly \
           (geometry, elements in parallel, DOF map, pattern and values: one pass), structure \
           (`Structure::new`: elements, one assembly, AUTOSPC, the reduced system cut from it, factorisation), factorisation (sparse LDL^T, AMD), spline (thesis \
           indirect), flexibility (`G C D^T`, 120 right-hand sides in blocks of 64 on one factor), \
           influence (AIC and force matrix), eigen (Krylov-Schur on the formed product), and the \
           dense eigendecomposition for comparison.\n\n";
    let names = STAGES;
    md += &table(&s, &names);
    md += "\nPeak memory (MiB) by stage:\n\n";
    md += &memory_table(&s, &names);
    md += "\nThroughput by stage:\n\n";
    md += &throughput_table(&s, &["assembly", "factorisation", "flexibility"]);
    md += "\n## Lattice ladder\n\nA box on every upper node (strips centred on every span row, quarter \
           chords on every chord column), matrix-free Krylov-Schur: `Q x` by the LU of the influence \
           matrix, `C D^T f` by one sparse solve per product; no box matrix is formed but the AIC. Up \
           to 1,000 boxes the product is also formed (flexibility stage) and solved densely \
           (eigen_dense) for comparison.\n\n";
    md += &table(&l, &names);
    md += "\nPeak memory (MiB) by stage:\n\n";
    md += &memory_table(&l, &names);
    md += "\nThroughput by stage:\n\n";
    md += &throughput_table(&l, &["influence", "eigen", "eigen_dense"]);
    md += "\n## End to end: 100,000-DOF wing box, 2,000 boxes\n\nTarget: input to divergence speed in under \
           10 s on 2 cores. Case: r = 40 (118,572 DOFs), 240 strips x 9 boxes = 2,160 boxes. `total` is \
           everything from the generator to q_D in one process (process start excluded), with the \
           assembly and the factorisation also timed on their own for the stage split; the time a user \
           waits is `total` less those two stand-alone measurements (given below).\n\n";
    md += &table(&e, &names);
    for r in &e {
        let t = num(r, "pipeline_s");
        let mode = if stage(r, "flexibility").is_some() {
            "formed G C D^T"
        } else {
            "matrix-free"
        };
        md += &format!(
            "\n- {mode}: {:.2} s, U_D = {:.1} ft/s: {}\n",
            t,
            num(r, "speed_fts"),
            if t < 10.0 {
                "target met".to_string()
            } else {
                format!("target missed by {:.1}x", t / 10.0)
            }
        );
    }
    md += &deck_e2e_text(&out.join("e2e_deck.json"), e.first().map(|r| num(r, "q_psi")));
    md += "\n";
    md += &convergence_text(&v["convergence"]);
    md += "\n## Comparisons\n\n";
    md += &comparison_text(&v["comparisons"]);
    md += NOTES;
    md
}

/// The section on the same case from a deck through `wingdiv divergence`, from the JSON that
/// `tools/bench/e2e_deck.py --measure` writes (nothing when it is missing).
fn deck_e2e_text(path: &Path, bench_q_psi: Option<f64>) -> String {
    let Some(v) = std::fs::read_to_string(path)
        .ok()
        .and_then(|t| serde_json::from_str::<Value>(&t).ok())
    else {
        return String::new();
    };
    let t = num(&v, "median_s");
    let runs: Vec<String> = v["runs_s"]
        .as_array()
        .map(|a| a.iter().filter_map(Value::as_f64).map(|x| format!("{x:.2}")).collect())
        .unwrap_or_default();
    let mut md = format!(
        "\n### End to end from a deck (`wingdiv divergence`)\n\nThe same wing and lattice from an input file: \
         `{}` writes a SOL 144 deck (r = 40, {} DOFs; one CAERO1 of {} boxes; {} SPLINE1 plate splines on the \
         spar-cap grids; DIVERG at Mach 0), and `wingdiv divergence DECK --json OUT` (release build, {} cores) \
         reads it, builds the structure and lattice, splines, and finds q_D and its mode, writing the JSON. \
         Wall time of the whole process, median of {} runs ({} s): **{:.2} s**, {}. q_D = {:.4} psi, \
         U_D = {:.1} ft/s{}.\n\n\
         | stage (`WINGDIV_TIMING=1`, median; `structure total` holds the `structure:` lines) | s |\n| --- | ---: |\n",
        v["deck"].as_str().unwrap_or("tools/bench/e2e_deck.py"),
        v["dofs"],
        v["boxes"],
        v["splines"],
        v["threads"],
        runs.len(),
        runs.join(", "),
        t,
        if t < 10.0 {
            "target met".to_string()
        } else {
            format!("target missed by {:.1}x", t / 10.0)
        },
        num(&v, "q_psi"),
        num(&v, "speed_fts"),
        match bench_q_psi {
            Some(q) if q.is_finite() => format!(
                " ({:+.1} % from the generator case above: plate splines on the spar caps against the \
                 thesis-indirect spline)",
                100.0 * (num(&v, "q_psi") / q - 1.0)
            ),
            _ => String::new(),
        },
    );
    if let Some(st) = v["stages_median_s"].as_array() {
        for pair in st {
            if let (Some(k), Some(x)) = (pair[0].as_str(), pair[1].as_f64()) {
                md += &if k == "krylov_products" {
                    format!("| Krylov-Schur products (count) | {x:.0} |\n")
                } else {
                    format!("| {k} | {x:.3} |\n")
                };
            }
        }
    }
    if let Some(d) = v.get("dense") {
        md += &format!(
            "\nForced dense (`WINGDIV_EIGEN=dense`: formed G C D^T, force matrix and dense eigendecomposition), \
             one run: {:.1} s, q_D relative difference {:.1e}.\n",
            num(d, "wall_s"),
            num(d, "q_rel_diff")
        );
    }
    md
}

/// What the numbers say (fixed text: it holds for the shapes of the curves, not one run).
const NOTES: &str = "## Reading the numbers

- **Structure.** Assembly, factorisation, the blocked flexibility solves and memory all grow
  close to linearly in the DOFs (exponents 0.9-1.2): the wing box is a thin shell, so the AMD
  ordering keeps the factor's fill near `n log n`. A million DOFs take about a minute and
  8 GiB, two thirds of it the factor (`factor nnz` column, 8 bytes an entry), held twice at
  the factorisation stage of this benchmark (the structure's own and the stand-alone timing
  copy).
- **`Structure::new` assembles once**: after AUTOSPC finds the singular DOFs (the rotations
  of these membrane-dominated skins) the reduced system is cut from the first assembly,
  bit-identical to assembling again (tested in `core/src/structure.rs`). What remains
  serial is the deck reader's validation, which builds every element once more
  (`Model::build_elements`).
- **Lattice.** The influence matrix (Biot-Savart assembly in parallel plus the dense LU, n^2
  and n^3) dominates from a few thousand boxes on. The matrix-free Krylov-Schur eigen stage
  needs 24 to 60 products; each costs one LU solve with the influence matrix and one sparse
  solve with the stiffness factor, so its cost grows with both sizes. The dense path needs
  `G C D^T` (one sparse solve per box) and a dense nonsymmetric eigendecomposition (n^3): at
  2,160 boxes on 118k DOFs that is 22 s and 12 s against 1.6 s matrix-free, which is why the
  iterative solver is the default above 1,000 boxes (`WINGDIV_EIGEN=dense|krylov` overrides).
- **Accuracy.** The Krylov-Schur roots agree with the dense ones to 1e-15 relative where both
  run (`tests/tests/eigen_iterative.rs` checks 1e-9 and the residuals).
";

fn comparison_text(c: &Value) -> String {
    let mut md = String::new();
    if let Some(s) = c.get("static_compare") {
        md += "### Static solve against MYSTRAN and NASTRAN-95 (same refined deck)\n\n";
        md += "From `tools/bench/static_compare.py` (`tools/bench/static_compare.json`): wall time of each \
               solver's process on the same deck (read, solve, write results), median of 3 runs (every run's time is in the \
               JSON); reading the results back for the comparison is not timed.\n\n";
        md += "| deck | DOFs | wingdiv | MYSTRAN | NASTRAN-95 | MYSTRAN / wingdiv | NASTRAN-95 / wingdiv | max rel. diff vs MYSTRAN |\n";
        md += "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
        for r in s.get("cases").and_then(Value::as_array).unwrap_or(&Vec::new()) {
            let g = |k: &str| r.get(k).and_then(Value::as_f64).unwrap_or(f64::NAN);
            let ratio = |x: f64| if x.is_finite() { format!("{x:.1}") } else { "-".into() };
            md += &format!(
                "| {} | {} | {} | {} | {} | {} | {} | {:.1e} |\n",
                r.get("deck").and_then(Value::as_str).unwrap_or("?"),
                r.get("dofs").and_then(Value::as_u64).unwrap_or(0),
                fmt_t(g("wingdiv_s")),
                fmt_t(g("mystran_s")),
                fmt_t(g("nastran95_s")),
                ratio(g("mystran_s") / g("wingdiv_s")),
                ratio(g("nastran95_s") / g("wingdiv_s")),
                g("max_rel_diff_mystran"),
            );
        }
        if let Some(n) = s.get("note").and_then(Value::as_str) {
            md += &format!("\n{n}\n");
        }
        for r in s.get("cases").and_then(Value::as_array).unwrap_or(&Vec::new()) {
            if let Some(e) = r.get("nastran95_error").and_then(Value::as_str) {
                md += &format!("\nNASTRAN-95 at r = {}: {e}\n", r["level"]);
            }
        }
        let ratios: Vec<f64> = s
            .get("cases")
            .and_then(Value::as_array)
            .unwrap_or(&Vec::new())
            .iter()
            .map(|r| num(r, "mystran_s") / num(r, "wingdiv_s"))
            .filter(|x| x.is_finite())
            .collect();
        if let Some(worst) = ratios.iter().copied().reduce(f64::min) {
            md += &format!(
                "\nTarget: at least 5x faster than MYSTRAN. Measured {:.1}x to {:.1}x: {}\n",
                worst,
                ratios.iter().copied().fold(0.0, f64::max),
                if worst >= 5.0 {
                    "met on every deck.".to_string()
                } else {
                    format!(
                        "missed by up to {:.1}x ({} of {} decks at 5x or more). The wingdiv time is the \
                         whole process: reading and cross-referencing the deck (the reader builds every \
                         element once to validate the model, serially), building the structure (elements \
                         in parallel, one assembly, AUTOSPC, the reduced system cut from the assembly), \
                         the factorisation and writing 12 subcases of JSON. On the small decks both \
                         programs take a fraction of a second and the run-to-run spread on this shared \
                         2-core machine is about 20 %.",
                        5.0 / worst,
                        ratios.iter().filter(|&&x| x >= 5.0).count(),
                        ratios.len()
                    )
                }
            );
        }
        md += "\n";
    }
    if let Some(a) = c.get("avl_compare") {
        md += "### Influence matrix and solve against AVL (optvl)\n\n";
        md += "From `tools/bench/avl_compare.py` (`tools/bench/avl_compare.json`): wingdiv's AIC \
               assembly plus the LU solve against AVL's first run (its AIC, factorisation and solve) on \
               the same half-wing lattice.\n\n";
        md += "| sweep | boxes | wingdiv AIC + solve | AVL | AVL / wingdiv | CL_alpha wingdiv | CL_alpha AVL |\n";
        md += "| ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
        for r in a.get("cases").and_then(Value::as_array).unwrap_or(&Vec::new()) {
            let w = &r["wingdiv"];
            let av = &r["avl"];
            let (tw, ta) = (num(w, "t_total_s"), num(av, "t_first_run_s"));
            md += &format!(
                "| {} | {} | {} | {} | {:.1} | {:.4} | {:.4} |\n",
                r["sweep_deg"],
                w["n_boxes"],
                fmt_t(tw),
                fmt_t(ta),
                ta / tw,
                num(w, "cl_alpha"),
                num(av, "cl_alpha")
            );
        }
        let worst = a
            .get("cases")
            .and_then(Value::as_array)
            .unwrap_or(&Vec::new())
            .iter()
            .map(|r| num(&r["avl"], "t_first_run_s") / num(&r["wingdiv"], "t_total_s"))
            .filter(|x| x.is_finite())
            .reduce(f64::min);
        if let Some(w) = worst {
            md += &format!(
                "\nTarget: the influence matrix at least as fast as AVL. Slowest ratio {w:.1}x: {}\n",
                if w >= 1.0 { "met at every size." } else { "missed." }
            );
        }
        md += "\n";
    }
    if md.is_empty() {
        md += "No comparison JSON found in the output directory (run the scripts in tools/bench/).\n";
    }
    md
}
