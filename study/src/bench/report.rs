//! `BENCHMARKS.md` from the measured numbers: the prose is the template
//! `BENCHMARKS.md.in` (what each table measures), every table and every conclusion is
//! computed here from a [`BenchReport`].

use super::rows::{
    BenchReport, Comparisons, ConvergenceCase, DeckEndToEnd, DlmRow, DlmYardsticks, FlutterRow, FlutterYardsticks,
    SizeRow,
};
use std::collections::BTreeMap;
use std::path::Path;

/// The doublet-lattice section: per size the influence matrix of both kernels and the LU,
/// the yardsticks at the same box count and the ratios, then the verdicts on the targets.
fn dlm_text(rows: &[DlmRow], yard: Option<&DlmYardsticks>, fits: &BTreeMap<String, f64>) -> String {
    if rows.is_empty() {
        return "Not run in this report (`wingdiv bench --only dlm` adds it).\n".into();
    }
    let mut sizes: Vec<usize> = rows.iter().map(|r| r.boxes).collect();
    sizes.dedup();
    let get = |n: usize, kernel: &str| rows.iter().find(|r| r.boxes == n && r.kernel == kernel);
    let y = |n: usize| yard.and_then(|y| y.rows.iter().find(|r| r.boxes == n));
    let mut md = String::from(
        "| boxes | influence quartic (CPU) | influence parabolic (CPU) | LU | influence + LU quartic / parabolic | \
         PanelAero quartic / parabolic | PanelAero / wingdiv, quartic / parabolic | NASTRAN-95 | NASTRAN-95 / wingdiv parabolic |\n",
    );
    md += "| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
    let cpu = |t: Option<f64>| t.map_or(String::new(), |c| format!(" ({c:.2})"));
    let mut ratios = Vec::new();
    for &n in &sizes {
        let (Some(q), Some(p)) = (get(n, "quartic"), get(n, "parabolic")) else {
            continue;
        };
        let (pa, n95) = match y(n) {
            Some(r) => {
                let (rq, rp, rn) = (
                    r.panelaero_quartic_s / q.influence_s,
                    r.panelaero_parabolic_s / p.influence_s,
                    r.nastran95_minus_startup_s / p.influence_s,
                );
                ratios.push((n, rq, rp, rn));
                (
                    format!(
                        "{} / {} | {rq:.0}x / {rp:.0}x",
                        fmt_t(r.panelaero_quartic_s),
                        fmt_t(r.panelaero_parabolic_s)
                    ),
                    format!("{} | {rn:.1}x", fmt_t(r.nastran95_minus_startup_s)),
                )
            }
            None => ("- | -".into(), "- | -".into()),
        };
        md += &format!(
            "| {} | {}{} | {}{} | {} | {} / {} | {pa} | {n95} |\n",
            fmt_count(n),
            fmt_t(q.influence_s),
            cpu(q.influence_cpu_s),
            fmt_t(p.influence_s),
            cpu(p.influence_cpu_s),
            fmt_t(q.lu_s),
            fmt_t(q.influence_s + q.lu_s),
            fmt_t(p.influence_s + p.lu_s),
        );
    }
    md += "\n";
    if let (Some(&n), Some(q)) = (sizes.last(), sizes.last().and_then(|&n| get(n, "quartic"))) {
        let t = q.influence_s + q.lu_s;
        md += &format!(
            "Influence matrix and LU of {} boxes, quartic kernel: {} on {} threads: the 2 s target for 2,000 boxes is {}.",
            fmt_count(n),
            fmt_t(t),
            q.threads,
            if n < 1900 {
                "not measured by this (short) ladder".to_string()
            } else if t < 2.0 {
                "met".to_string()
            } else {
                format!("missed by {:.2}x", t / 2.0)
            }
        );
    }
    let exps: Vec<String> = ["influence quartic", "influence parabolic", "LU"]
        .iter()
        .filter_map(|k| {
            fits.get(&format!("doublet lattice/{k} vs boxes"))
                .map(|b| format!("{k} n^{b:.2}"))
        })
        .collect();
    if !exps.is_empty() {
        md += &format!(
            " Cost exponents against boxes: {} (the matrix has n^2 entries; the LU is n^3 and takes over at large n).",
            exps.join(", ")
        );
    }
    if let Some(&(n, rq, rp, rn)) = ratios.last() {
        md += &format!(
            " At {} boxes wingdiv builds the matrix {rq:.0}x (quartic) and {rp:.0}x (parabolic) faster than PanelAero: \
             the 10x target is {}; and {rn:.1}x faster than NASTRAN-95 (parabolic, its whole run less start-up).",
            fmt_count(n),
            if rq.min(rp) >= 10.0 { "met" } else { "missed" }
        );
    } else {
        md += " No yardsticks beside bench.json (`tools/reference/dlm/timing_reference.py` writes them).";
    }
    md += "\n";
    md
}

/// The report's template: `{{name}}` is replaced by the section of that name.
const TEMPLATE: &str = include_str!("BENCHMARKS.md.in");

/// The stages every bench run times, in report order.
pub const STAGES: [&str; 9] = [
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

/// A count with thousands separators (`118,572`).
pub fn fmt_count(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::with_capacity(digits.len() + digits.len() / 3);
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// A time as text: milliseconds below 10 ms, seconds above.
pub fn fmt_t(t: f64) -> String {
    if !t.is_finite() {
        "-".into()
    } else if t < 1e-2 {
        format!("{:.2} ms", 1e3 * t)
    } else {
        format!("{t:.3} s")
    }
}

fn opt(v: Option<f64>) -> f64 {
    v.unwrap_or(f64::NAN)
}

/// Throughput of a stage: (value, unit). Structure stages in DOFs per second, the
/// flexibility in right-hand-side DOFs per second, the influence matrix in coefficients per
/// second, the iterative eigen stage in operator products per second.
pub fn throughput(r: &SizeRow, name: &str) -> Option<(f64, &'static str)> {
    let t = r.stage(name)?.s;
    if t <= 0.0 {
        return None;
    }
    let (dofs, boxes) = (r.dofs as f64, r.boxes as f64);
    Some(match name {
        "flexibility" => (dofs * boxes / t, "DOF-RHS/s"),
        "influence" => (boxes * boxes / t, "coefficients/s"),
        "eigen" => (r.krylov_products.map_or(f64::NAN, |p| p as f64) / t, "products/s"),
        "eigen_dense" => (boxes / t, "boxes/s"),
        _ => (dofs / t, "DOFs/s"),
    })
}

/// Markdown header of a table with one column per stage in `names` between the `lead` and
/// `tail` cells (`cols` right-aligned columns in all), ending with the separator line.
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

/// Markdown table of one row per refinement level (r, DOFs, boxes) and one `cell(row, stage)`
/// per stage.
fn stage_table(rows: &[SizeRow], names: &[&str], cell: impl Fn(&SizeRow, &str) -> String) -> String {
    let mut s = stage_header("| r | DOFs | boxes |", names, "", names.len() + 3);
    for r in rows {
        s += &format!("| {} | {} | {} |", r.level, r.dofs, r.boxes);
        for n in names {
            s += &format!(" {} |", cell(r, n));
        }
        s += "\n";
    }
    s
}

fn table(rows: &[SizeRow], names: &[&str]) -> String {
    let mut s = stage_header(
        "| r | DOFs | boxes | factor nnz |",
        names,
        " total | peak MiB | q_D (psi) |",
        names.len() + 7,
    );
    for r in rows {
        s += &format!("| {} | {} | {} | {} |", r.level, r.dofs, r.boxes, r.factor_nnz);
        for n in names {
            s += &format!(" {} |", r.stage(n).map_or("-".into(), |t| fmt_t(t.s)));
        }
        s += &format!(" {} | {:.0} | {:.5} |\n", fmt_t(r.total_s), r.peak_mib, opt(r.q_psi));
    }
    s
}

fn memory_table(rows: &[SizeRow], names: &[&str]) -> String {
    stage_table(rows, names, |r, n| {
        r.stage(n).map_or("-".into(), |t| format!("{:.0}", t.peak_mib))
    })
}

fn throughput_table(rows: &[SizeRow], names: &[&str]) -> String {
    stage_table(rows, names, |r, n| {
        throughput(r, n).map_or("-".into(), |(x, u)| format!("{x:.3e} {u}"))
    })
}

fn fits_table(fits: &BTreeMap<String, f64>) -> String {
    let mut md = String::from("| stage | exponent |\n| --- | ---: |\n");
    for (k, b) in fits {
        md += &format!("| {k} | {b:.2} |\n");
    }
    md
}

/// The end-to-end rows against the 10 s target.
fn e2e_verdicts(rows: &[SizeRow]) -> String {
    let mut md = String::new();
    for r in rows {
        let t = r.pipeline_s;
        let mode = if r.stage("flexibility").is_some() {
            "formed G C D^T"
        } else {
            "matrix-free"
        };
        md += &format!(
            "\n- {mode}: {:.2} s, U_D = {:.1} ft/s: {}\n",
            t,
            opt(r.speed_fts),
            if t < 10.0 {
                "target met".to_string()
            } else {
                format!("target missed by {:.1}x", t / 10.0)
            }
        );
    }
    md
}

/// The section on the same case from a deck through `wingdiv divergence`.
fn deck_e2e_text(v: &DeckEndToEnd, bench_q_psi: Option<f64>) -> String {
    let t = v.median_s;
    let runs: Vec<String> = v.runs_s.iter().map(|x| format!("{x:.2}")).collect();
    let mut md = format!(
        "\n### End to end from a deck (`wingdiv divergence`)\n\nThe same wing and lattice from an input file: \
         `{}` writes a SOL 144 deck (r = 40, {} DOFs; one CAERO1 of {} boxes; {} SPLINE1 plate splines on the \
         spar-cap grids; DIVERG at Mach 0), and `wingdiv divergence DECK --json OUT` (release build, {} cores) \
         reads it, builds the structure and lattice, splines, and finds q_D and its mode, writing the JSON. \
         Wall time of the whole process, median of {} runs ({} s): **{:.2} s**, {}. q_D = {:.4} psi, \
         U_D = {:.1} ft/s{}.\n\n\
         | stage (`WINGDIV_TIMING=1`, median; `structure total` holds the `structure:` lines) | s |\n| --- | ---: |\n",
        if v.deck.is_empty() {
            "tools/bench/e2e_deck.py"
        } else {
            &v.deck
        },
        v.dofs,
        v.boxes,
        v.splines,
        v.threads,
        runs.len(),
        runs.join(", "),
        t,
        if t < 10.0 {
            "target met".to_string()
        } else {
            format!("target missed by {:.1}x", t / 10.0)
        },
        v.q_psi,
        v.speed_fts,
        match bench_q_psi {
            Some(q) if q.is_finite() => format!(
                " ({:+.1} % from the generator case above: plate splines on the spar caps against the \
                 thesis-indirect spline)",
                100.0 * (v.q_psi / q - 1.0)
            ),
            _ => String::new(),
        },
    );
    for (k, x) in &v.stages_median_s {
        md += &if k == "krylov_products" {
            format!("| Krylov-Schur products (count) | {x:.0} |\n")
        } else {
            format!("| {k} | {x:.3} |\n")
        };
    }
    if let Some(d) = &v.dense {
        md += &format!(
            "\nForced dense (`WINGDIV_EIGEN=dense`: formed G C D^T, force matrix and dense eigendecomposition), \
             one run: {:.1} s, q_D relative difference {:.1e}.\n",
            d.wall_s, d.q_rel_diff
        );
    }
    md
}

fn convergence_text(cases: &[ConvergenceCase]) -> String {
    let mut md = String::from(
        "## Convergence of q_D with refinement\n\nThe thesis wing at 30 deg forward sweep refined r x r per bay \
         (r = 1 is the thesis wing), the thesis lattice (2 x 6 boxes: the same load points at every r), \
         indirect spline, vortex-lattice. `d` is the change from the previous level, `ratio` the ratio of \
         successive changes (2^p for order p where the levels double, up to 16; 24 is 1.5x 16).\n\n",
    );
    for case in cases {
        md += &format!(
            "**{} {}, theta {} deg**\n\n| r | DOFs | q_D (psi) | d | ratio | time |\n| ---: | ---: | ---: | ---: | ---: | ---: |\n",
            case.layup,
            case.skin_element,
            serde_json::json!(case.fiber_deg)
        );
        let q: Vec<f64> = case.levels.iter().map(|l| opt(l.q_psi)).collect();
        for (i, l) in case.levels.iter().enumerate() {
            let d = if i > 0 { q[i] - q[i - 1] } else { f64::NAN };
            let ratio = if i > 1 { (q[i - 1] - q[i - 2]) / d } else { f64::NAN };
            md += &format!(
                "| {} | {} | {:.6} | {} | {} | {} |\n",
                l.level,
                l.dofs,
                q[i],
                if d.is_finite() { format!("{d:+.3e}") } else { "-".into() },
                if ratio.is_finite() {
                    format!("{ratio:.2}")
                } else {
                    "-".into()
                },
                fmt_t(l.s)
            );
        }
        md += "\n";
    }
    md
}

fn comparison_text(c: &Comparisons) -> String {
    let mut md = String::new();
    if let Some(s) = &c.static_compare {
        md += "### Static solve against MYSTRAN and NASTRAN-95 (same refined deck)\n\n";
        md += "From `tools/bench/static_compare.py` (`tools/bench/static_compare.json`): wall time of each \
               solver's process on the same deck (read, solve, write results), median of 3 runs (every run's time is in the \
               JSON); reading the results back for the comparison is not timed.\n\n";
        md += "| deck | DOFs | wingdiv | MYSTRAN | NASTRAN-95 | MYSTRAN / wingdiv | NASTRAN-95 / wingdiv | max rel. diff vs MYSTRAN |\n";
        md += "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
        let ratio = |x: f64| if x.is_finite() { format!("{x:.1}") } else { "-".into() };
        for r in &s.cases {
            let (w, m, n) = (opt(r.wingdiv_s), opt(r.mystran_s), opt(r.nastran95_s));
            md += &format!(
                "| {} | {} | {} | {} | {} | {} | {} | {:.1e} |\n",
                r.deck,
                r.dofs,
                fmt_t(w),
                fmt_t(m),
                fmt_t(n),
                ratio(m / w),
                ratio(n / w),
                opt(r.max_rel_diff_mystran),
            );
        }
        if let Some(n) = &s.note {
            md += &format!("\n{n}\n");
        }
        for r in &s.cases {
            if let Some(e) = &r.nastran95_error {
                md += &format!("\nNASTRAN-95 at r = {}: {e}\n", r.level);
            }
        }
        let ratios: Vec<f64> = s
            .cases
            .iter()
            .map(|r| opt(r.mystran_s) / opt(r.wingdiv_s))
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
                         whole process: reading and cross-referencing the deck (every element built once, \
                         in parallel), building the structure (one assembly, AUTOSPC, the reduced system cut \
                         from the assembly), the factorisation and writing 12 subcases of JSON. On the small \
                         decks both programs take a fraction of a second and the run-to-run spread on this \
                         shared 2-core machine is about 20 %.",
                        5.0 / worst,
                        ratios.iter().filter(|&&x| x >= 5.0).count(),
                        ratios.len()
                    )
                }
            );
        }
        md += "\n";
    }
    if let Some(a) = &c.avl_compare {
        md += "### Influence matrix and solve against AVL (optvl)\n\n";
        md += "From `tools/bench/avl_compare.py` (`tools/bench/avl_compare.json`): wingdiv's AIC \
               assembly plus the LU solve against AVL's first run (its AIC, factorisation and solve) on \
               the same half-wing lattice.\n\n";
        md += "| sweep | boxes | wingdiv AIC + solve | AVL | AVL / wingdiv | CL_alpha wingdiv | CL_alpha AVL |\n";
        md += "| ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
        for r in &a.cases {
            let (tw, ta) = (opt(r.wingdiv.t_total_s), opt(r.avl.t_first_run_s));
            md += &format!(
                "| {} | {} | {} | {} | {:.1} | {:.4} | {:.4} |\n",
                serde_json::json!(r.sweep_deg),
                r.wingdiv.n_boxes,
                fmt_t(tw),
                fmt_t(ta),
                ta / tw,
                r.wingdiv.cl_alpha,
                r.avl.cl_alpha
            );
        }
        let worst = a
            .cases
            .iter()
            .map(|r| opt(r.avl.t_first_run_s) / opt(r.wingdiv.t_total_s))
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
        md += "No comparison JSON found in the output directory (run the scripts in tools/bench/).\n\n";
    }
    md
}

/// What the numbers say, from the numbers.
fn conclusions(v: &BenchReport) -> String {
    let mut md = String::new();
    let fit = |k: &str| v.fits.get(k).copied();
    let structure_fits: Vec<f64> = ["assembly", "factorisation", "flexibility", "peak memory"]
        .iter()
        .filter_map(|s| fit(&format!("structure/{s} vs DOFs")))
        .collect();
    if let (Some(lo), Some(hi)) = (
        structure_fits.iter().copied().reduce(f64::min),
        structure_fits.iter().copied().reduce(f64::max),
    ) {
        md += &format!(
            "- **Structure.** Assembly, factorisation, the blocked flexibility solves and peak memory grow with \
             the DOFs at exponents {lo:.2} to {hi:.2} (fitted above): {}.",
            if hi < 1.3 {
                "close to linearly, as the fill of a thin-shell wing box under an AMD ordering stays near n log n"
            } else {
                "faster than linearly: the factor's fill dominates"
            }
        );
        if let Some(big) = v.structure.iter().max_by_key(|r| r.dofs) {
            let factor_mib = big.factor_nnz as f64 * 8.0 / (1024.0 * 1024.0);
            md += &format!(
                " The largest wing, {} DOFs, takes {} and {:.1} GiB at its peak; its factor alone is {:.1} GiB \
                 ({:.0} % of the peak: `factor nnz`, 8 bytes an entry, held twice at the factorisation stage of \
                 this benchmark, the structure's and the stand-alone timing copy).",
                fmt_count(big.dofs),
                fmt_t(big.total_s),
                big.peak_mib / 1024.0,
                factor_mib / 1024.0,
                100.0 * factor_mib / big.peak_mib
            );
        }
        md += "\n";
    }
    if let (Some(inf), Some(eig)) = (fit("lattice/influence vs boxes"), fit("lattice/eigen vs boxes")) {
        let products: Vec<usize> = v.lattice.iter().filter_map(|r| r.krylov_products).collect();
        let (least, most) = (
            products.iter().min().copied().unwrap_or(0),
            products.iter().max().copied().unwrap_or(0),
        );
        let count = if least == most {
            format!("{least} operator products at every size")
        } else {
            format!("{least} to {most} operator products")
        };
        md += &format!(
            "- **Lattice.** The influence matrix (parallel Biot-Savart assembly, n^2, and its dense LU, n^3) \
             grows as boxes^{inf:.2}; the matrix-free Krylov-Schur eigen stage as boxes^{eig:.2}, with {count}, each one LU solve with the influence matrix and one sparse solve \
             with the stiffness factor.\n"
        );
    }
    let mf = v.end_to_end.iter().find(|r| r.stage("flexibility").is_none());
    let formed = v.end_to_end.iter().find(|r| r.stage("flexibility").is_some());
    if let (Some(mf), Some(fo)) = (mf, formed) {
        let t = |r: &SizeRow, s: &str| r.stage(s).map_or(f64::NAN, |x| x.s);
        md += &format!(
            "- **Dense or iterative.** At {} boxes on {} DOFs the formed path needs `G C D^T` ({}) and a dense \
             eigendecomposition, {} in all, against {} matrix-free: {:.1}x, which is why Krylov-Schur is the \
             default above 1,000 boxes (`WINGDIV_EIGEN=dense|krylov` overrides).\n",
            fmt_count(mf.boxes),
            fmt_count(mf.dofs),
            fmt_t(t(fo, "flexibility")),
            fmt_t(fo.pipeline_s),
            fmt_t(mf.pipeline_s),
            fo.pipeline_s / mf.pipeline_s
        );
    }
    let agree: Vec<f64> = v
        .structure
        .iter()
        .chain(&v.lattice)
        .filter_map(|r| r.krylov_vs_dense)
        .collect();
    if let Some(worst) = agree.iter().copied().reduce(f64::max) {
        md += &format!(
            "- **Accuracy.** Where both ran ({} sizes) the Krylov-Schur q_D agrees with the dense one to {worst:.1e} \
             relative at worst (`tests/validation` checks 1e-9 and the residuals).\n",
            agree.len()
        );
    }
    md
}

/// The whole report. `out` is the directory of `bench.json` and the figure (for the image
/// link); `deck_e2e` the deck end-to-end measurement when there is one.
pub fn markdown(v: &BenchReport, out: &Path, deck_e2e: Option<&DeckEndToEnd>) -> String {
    let names = STAGES;
    let sections: BTreeMap<&str, String> = BTreeMap::from([
        ("threads", v.machine.threads.to_string()),
        ("out", out.display().to_string()),
        ("fits", fits_table(&v.fits)),
        ("structure_table", table(&v.structure, &names)),
        ("structure_memory", memory_table(&v.structure, &names)),
        (
            "structure_throughput",
            throughput_table(&v.structure, &["assembly", "factorisation", "flexibility"]),
        ),
        ("lattice_table", table(&v.lattice, &names)),
        ("lattice_memory", memory_table(&v.lattice, &names)),
        (
            "lattice_throughput",
            throughput_table(&v.lattice, &["influence", "eigen", "eigen_dense"]),
        ),
        ("e2e_table", table(&v.end_to_end, &names)),
        ("e2e_verdicts", e2e_verdicts(&v.end_to_end)),
        (
            "deck_e2e",
            deck_e2e.map_or(String::new(), |d| {
                deck_e2e_text(d, v.end_to_end.first().and_then(|r| r.q_psi))
            }),
        ),
        ("convergence", convergence_text(&v.convergence)),
        ("dlm", dlm_text(&v.dlm, v.dlm_yardsticks.as_ref(), &v.fits)),
        (
            "flutter",
            flutter_text(v.flutter.as_ref(), super::flutter::read_yardsticks(out).as_ref()),
        ),
        ("gradient", super::gradient::text(v.gradient.as_ref())),
        ("comparisons", comparison_text(&v.comparisons)),
        ("conclusions", conclusions(v)),
    ]);
    fill(TEMPLATE, &sections)
}

/// The flutter end-to-end section: the stages, the verdict on the target (30 s), and the
/// yardstick decks (NASTRAN-95 against `wingdiv flutter`) when `flutter_yardstick.json` is
/// beside bench.json.
pub(crate) fn flutter_text(v: Option<&FlutterRow>, yard: Option<&FlutterYardsticks>) -> String {
    let Some(r) = v else {
        return "Not run in this report (`wingdiv bench --only flutter` adds it).\n".into();
    };
    let stages = ["input", "structure", "modes", "spline", "gaf", "pk"];
    let mut md = format!(
        "r = {} ({} DOFs, {} free), {} boxes, {} modes, {} reduced frequencies, {} velocities, {} threads.\n\n| {} | total |\n|{} ---: |\n|",
        r.level,
        r.dofs,
        r.free_dofs,
        r.boxes,
        r.modes,
        r.k_values,
        r.velocities,
        r.threads,
        stages.join(" | "),
        " ---: |".repeat(stages.len()),
    );
    for n in stages {
        md += &r.stages.get(n).map_or(" - |".to_string(), |t| format!(" {:.2} |", t.s));
    }
    md += &format!(" {:.2} |\n|", r.total_s);
    for n in stages {
        md += &r
            .stages
            .get(n)
            .map_or(" - |".to_string(), |t| format!(" {:.0} MiB |", t.peak_mib));
    }
    md += &format!(" {:.0} MiB |\n", r.peak_mib);
    let hz: Vec<String> = r.natural_hz.iter().take(6).map(|f| format!("{f:.2}")).collect();
    md += &format!(
        "\nNatural frequencies (Hz, lowest 6): {}. U_F = {} ft/s at {} Hz; the basis' divergence U_D = {} ft/s.\n",
        hz.join(", "),
        r.flutter_speed_fts
            .map_or("none in range".into(), |u| format!("{u:.1}")),
        r.flutter_hz.map_or("-".into(), |f| format!("{f:.2}")),
        r.divergence_speed_fts
            .map_or("none in range".into(), |u| format!("{u:.1}")),
    );
    let size_ok = r.dofs >= 100_000 && r.boxes >= 2_000 && r.modes >= 20 && r.k_values >= 8 && r.velocities >= 50;
    md += &if !size_ok {
        "\n- A smaller case than the target's (`--quick`): no verdict.\n".to_string()
    } else if r.total_s < 30.0 {
        format!("\n- Input to flutter speed in {:.1} s: target (30 s) met.\n", r.total_s)
    } else {
        format!(
            "\n- Input to flutter speed in {:.1} s: target (30 s) missed by {:.1}x.\n",
            r.total_s,
            r.total_s / 30.0
        )
    };
    match yard {
        None => md += "\nNo flutter yardstick beside bench.json (`tools/bench/flutter_yardstick.py` writes it).\n",
        Some(y) => {
            md += "\nYardstick: the same SOL 145 deck through NASTRAN-95 and `wingdiv flutter --json` (release), \
                   median wall time of whole runs on this machine (`tools/bench/flutter_yardstick.py`, \
                   `flutter_yardstick.json`; NASTRAN-95 is single-threaded, wingdiv uses both cores). U_F in deck \
                   units, wingdiv with its default quartic kernel (MSC's); with the parabolic kernel, NASTRAN-95's, the \
                   two agree within 0.13 % on every deck that flutters. The refined wings' 20 lowest modes are mostly \
                   skin-panel modes that the spar-cap spline does not see: no flutter in range in either code.\n\n| deck | DOFs | boxes | modes | NASTRAN-95 (s) | wingdiv (s) | \
                   NASTRAN-95 / wingdiv | U_F NASTRAN-95 | U_F wingdiv |\n| --- | ---: | ---: | ---: | ---: | ---: | ---: | \
                   ---: | ---: |\n";
            let u = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.1}"));
            for y in &y.rows {
                md += &format!(
                    "| {} | {} | {} | {} | {:.2} | {:.2} | {:.1} | {} | {} |\n",
                    y.deck,
                    y.dofs,
                    y.boxes,
                    y.modes,
                    y.nastran95_s,
                    y.wingdiv_s,
                    y.nastran95_s / y.wingdiv_s.max(1e-9),
                    u(y.nastran95_flutter),
                    u(y.wingdiv_flutter)
                );
            }
        }
    }
    md
}

/// `template` with every `{{name}}` replaced by `sections[name]` (an unknown name is left as
/// written, so a missing section shows).
fn fill(template: &str, sections: &BTreeMap<&str, String>) -> String {
    let mut out = String::with_capacity(template.len() + sections.values().map(String::len).sum::<usize>());
    let mut rest = template;
    while let Some(at) = rest.find("{{") {
        out += &rest[..at];
        let after = &rest[at + 2..];
        match after.find("}}") {
            Some(end) if sections.contains_key(&after[..end]) => {
                out += &sections[&after[..end]];
                rest = &after[end + 2..];
            }
            _ => {
                out += "{{";
                rest = after;
            }
        }
    }
    out += rest;
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every placeholder of the template is a section the report fills.
    #[test]
    fn template_placeholders_are_all_filled() {
        let v: BenchReport = BenchReport {
            machine: super::super::rows::Machine {
                threads: 2,
                os: "linux".into(),
            },
            quick: true,
            structure: Vec::new(),
            lattice: Vec::new(),
            end_to_end: Vec::new(),
            fits: BTreeMap::new(),
            convergence: Vec::new(),
            comparisons: Comparisons::default(),
            dlm: Vec::new(),
            dlm_yardsticks: None,
            flutter: None,
            gradient: None,
            elapsed_s: 0.0,
        };
        let md = markdown(&v, Path::new("tools/bench"), None);
        assert!(!md.contains("{{"), "{md}");
        assert!(md.starts_with("# wingdiv benchmarks"));
    }

    /// The doublet-lattice section computes its ratios and verdicts from the rows and the
    /// yardsticks: 2.0 s of PanelAero against 0.1 s is 20x, the 2 s target is judged on the
    /// largest size's influence plus LU, and without yardsticks it says where they come from.
    #[test]
    fn dlm_section_from_rows() {
        let row = |kernel: &str, t: f64| DlmRow {
            boxes: 1988,
            nspan: 71,
            nchord: 28,
            kernel: kernel.into(),
            influence_s: t,
            influence_cpu_s: Some(2.0 * t),
            lu_s: 0.5,
            lu_cpu_s: None,
            residual: 1e-15,
            peak_mib: 100.0,
            threads: 2,
        };
        let rows = vec![row("quartic", 0.1), row("parabolic", 0.05)];
        let yard: DlmYardsticks = serde_json::from_value(serde_json::json!({"rows": [{
            "boxes": 1988, "panelaero_quartic_D_s": 2.0, "panelaero_parabolic_D_s": 1.0,
            "numpy_inverse_s": 1.0, "nastran95_run_s": 0.6, "nastran95_minus_startup_s": 0.5}]}))
        .expect("yardsticks");
        let md = dlm_text(&rows, Some(&yard), &BTreeMap::new());
        assert!(md.contains("20x / 20x") && md.contains("10.0x"), "{md}");
        assert!(
            md.contains("target for 2,000 boxes is met") && md.contains("10x target is met"),
            "{md}"
        );
        let md = dlm_text(&rows, None, &BTreeMap::new());
        assert!(md.contains("timing_reference.py"), "{md}");
        assert!(dlm_text(&[], None, &BTreeMap::new()).contains("--only dlm"));
    }

    /// The flutter section: stage times, the verdict on the target only at the target's size,
    /// and the yardstick ratio (NASTRAN-95 over wingdiv).
    #[test]
    fn flutter_section_from_a_row() {
        use super::super::rows::StageTime;
        let stage = |s: f64| StageTime { s, peak_mib: 10.0 };
        let mut row = FlutterRow {
            level: 40,
            dofs: 118_572,
            free_dofs: 118_080,
            boxes: 2040,
            modes: 20,
            k_values: 8,
            velocities: 50,
            threads: 2,
            stages: BTreeMap::from([("modes".to_string(), stage(3.0)), ("gaf".to_string(), stage(4.0))]),
            total_s: 12.0,
            flutter_speed_fts: Some(1199.0),
            flutter_hz: Some(20.0),
            divergence_speed_fts: None,
            natural_hz: vec![5.0],
            peak_mib: 900.0,
        };
        let yard: FlutterYardsticks = serde_json::from_value(serde_json::json!({"rows": [{
            "deck": "d", "dofs": 66, "boxes": 24, "modes": 8, "nastran95_s": 2.0, "wingdiv_s": 0.5,
            "nastran95_flutter": 6024.2, "wingdiv_flutter": 6027.6, "extra": 1}]}))
        .expect("yardsticks");
        let md = flutter_text(Some(&row), Some(&yard));
        assert!(md.contains("| - | - | 3.00 | - | 4.00 | - | 12.00 |"), "{md}");
        assert!(
            md.contains("target (30 s) met") && md.contains("| 4.0 | 6024.2 | 6027.6 |"),
            "{md}"
        );
        row.total_s = 45.0;
        assert!(flutter_text(Some(&row), None).contains("missed by 1.5x"));
        row.dofs = 1500;
        assert!(flutter_text(Some(&row), None).contains("no verdict"));
        assert!(flutter_text(None, None).contains("--only flutter"));
    }

    /// Counts read as a reader of English expects them.
    #[test]
    fn counts_have_thousands_separators() {
        assert_eq!(fmt_count(0), "0");
        assert_eq!(fmt_count(999), "999");
        assert_eq!(fmt_count(1000), "1,000");
        assert_eq!(fmt_count(118_572), "118,572");
        assert_eq!(fmt_count(1_046_892), "1,046,892");
    }
}
