//! `report.md`: what the run did, its summary table, and each thesis claim marked as holding or
//! not, with the numbers that decide it.
//!
//! The report holds no timings and no paths outside the output directory, so the same study
//! gives the same report byte for byte. The claims arrive already evaluated (by the study
//! engine, as [`ClaimResult`]s); this module only presents them.

use crate::select::{self, FIELDS, Field};
use crate::{VizError, write_atomic};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use wingdiv_core::results::{CaseResult, ClaimResult, StudyInfo, Verdict};

/// The name of the report.
pub const REPORT_FILE: &str = "report.md";

/// The report as Markdown. `figures` are the figure files written beside it (their file names
/// are linked; PNGs are shown inline).
pub fn report_markdown(
    info: &StudyInfo,
    results: &[&CaseResult],
    claims: &[ClaimResult],
    figures: &[PathBuf],
) -> String {
    let mut md = String::new();
    let n = results.len();
    let failed: Vec<&CaseResult> = results.iter().copied().filter(|r| r.error.is_some()).collect();
    let diverging = results.iter().filter(|r| r.diverges).count();
    let _ = writeln!(md, "# wingdiv study: {}\n", info.name);
    if n < info.n_cases {
        let _ = writeln!(
            md,
            "**The run was stopped early: {n} of {} cases finished.** The tables hold those.\n",
            info.n_cases
        );
    }
    let _ = writeln!(md, "- cases: {n} of {}", info.n_cases);
    let _ = writeln!(
        md,
        "- diverging: {diverging}; not diverging: {}; failed: {}",
        n - diverging - failed.len(),
        failed.len()
    );
    let _ = writeln!(
        md,
        "- units: {}, dynamic pressure in psi, speeds U_D = sqrt(2 q_D / ρ) in ft/s with ρ = {} slug/ft³",
        info.units, info.density_slug_ft3
    );
    if !info.description.is_empty() {
        let _ = writeln!(md, "- study: {}", info.description);
    }
    for a in &info.aero_settings {
        let _ = writeln!(md, "- aero-model settings: {a}");
    }
    if info.aero_settings.iter().any(|a| a.contains("aligned_limit")) {
        let _ = writeln!(
            md,
            "- note: on the thesis layout at 15 deg sweep a control point has exactly the x of another box's vortex point \
             outside its span, where Eq 17 reads 0/0 (the thesis' Appendix A warns of this); aligned_limit takes the \
             formula's finite limit there"
        );
    }
    let _ = writeln!(md, "- every case: `results.csv`, `results.json`\n");

    summary_table(&mut md, results);
    flutter_section(&mut md, results);
    claims_section(&mut md, claims);

    if !failed.is_empty() {
        let _ = writeln!(md, "## Failed cases\n");
        for r in &failed {
            let _ = writeln!(md, "- `{}`: {}", r.case, cell(r.error.as_deref().unwrap_or("")));
        }
        md.push('\n');
    }

    let pngs: Vec<String> = figures
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .filter_map(|p| p.file_name().map(|f| f.to_string_lossy().into_owned()))
        .collect();
    if !pngs.is_empty() {
        let _ = writeln!(md, "## Figures\n");
        for png in &pngs {
            let stem = png.trim_end_matches(".png");
            let _ = writeln!(md, "### {stem}\n\n![{stem}]({png})\n\n[SVG]({stem}.svg)\n");
        }
    }
    md
}

/// Write `report.md` into `dir`; returns its path.
pub fn write_report(
    dir: &Path,
    info: &StudyInfo,
    results: &[&CaseResult],
    claims: &[ClaimResult],
    figures: &[PathBuf],
) -> Result<PathBuf, VizError> {
    let path = dir.join(REPORT_FILE);
    write_atomic(&path, report_markdown(info, results, claims, figures).as_bytes())?;
    Ok(path)
}

/// One row per configuration and sweep: U_D at θ = 0, the best θ and the θs without divergence.
fn summary_table(md: &mut String, results: &[&CaseResult]) {
    let ok: Vec<&CaseResult> = results.iter().copied().filter(|r| r.error.is_none()).collect();
    if ok.is_empty() {
        let _ = writeln!(md, "## Summary\n\nNo case finished without error.\n");
        return;
    }
    let show_mach = !select::varying(&ok, &[Field::Mach]).is_empty() || ok.iter().any(|r| r.mach != 0.0);
    let show_params = ok.iter().any(|r| !r.params.is_empty());
    let _ = writeln!(md, "## Summary\n");
    let _ = writeln!(
        md,
        "U_D(0) is the divergence speed at θ = 0 (or of the wing without fibers); the best θ is the \
         fiber angle of the highest U_D; \"none\" means no positive real root: the wing does not diverge.\n"
    );
    let mut head = vec!["skin", "layup", "element", "aero", "spline", "symmetry"];
    if show_mach {
        head.push("Mach");
    }
    if show_params {
        head.push("parameters");
    }
    head.extend([
        "Λ (deg)",
        "q_D(0) (psi)",
        "U_D(0) (ft/s)",
        "best θ (deg)",
        "best U_D (ft/s)",
        "max U_D/U_D(0)",
        "θ without divergence (deg)",
    ]);
    let _ = writeln!(md, "| {} |", head.join(" | "));
    let _ = writeln!(md, "|{}", "---|".repeat(head.len()));
    for (_, cases) in select::groups(&ok, &FIELDS) {
        let mut sweeps: Vec<f64> = Vec::new();
        for r in &cases {
            if !sweeps.contains(&r.sweep_deg) {
                sweeps.push(r.sweep_deg);
            }
        }
        sweeps.sort_by(f64::total_cmp);
        for sweep in sweeps {
            let at: Vec<&CaseResult> = cases.iter().copied().filter(|r| r.sweep_deg == sweep).collect();
            let r0 = at.iter().copied().find(|r| select::at_zero_fiber(r));
            let mut row: Vec<String> = [
                Field::Skin,
                Field::Layup,
                Field::SkinElement,
                Field::Aero,
                Field::Spline,
                Field::Symmetry,
            ]
            .iter()
            .map(|f| f.value(at[0]))
            .collect();
            if show_mach {
                row.push(Field::Mach.value(at[0]));
            }
            if show_params {
                row.push(cell(&Field::Params.value(at[0])));
            }
            row.push(fmt(sweep, 0));
            row.push(r0.map_or("-".into(), |r| value_or_none(r, r.q_psi, 5)));
            row.push(r0.map_or("-".into(), |r| value_or_none(r, r.speed_fts, 1)));
            let fibered: Vec<&CaseResult> = at.iter().copied().filter(|r| r.fiber_deg.is_some()).collect();
            if fibered.len() > 1 {
                let best = fibered
                    .iter()
                    .filter(|r| r.diverges)
                    .filter_map(|r| Some((r.fiber_deg?, r.speed_fts?, r.ratio)))
                    .max_by(|a, b| a.1.total_cmp(&b.1));
                match best {
                    Some((th, u, ratio)) => {
                        row.push(fmt(th, 0));
                        row.push(fmt(u, 1));
                        row.push(ratio.map_or("-".into(), |q| fmt(q, 3)));
                    }
                    None => row.extend(["-".into(), "none".into(), "-".into()]),
                }
                let nd: Vec<String> = fibered
                    .iter()
                    .filter(|r| !r.diverges)
                    .filter_map(|r| r.fiber_deg)
                    .map(|t| fmt(t, 0))
                    .collect();
                row.push(if nd.is_empty() { "-".into() } else { nd.join(", ") });
            } else {
                row.extend(["-".into(), "-".into(), "-".into(), "-".into()]);
            }
            let _ = writeln!(md, "| {} |", row.join(" | "));
        }
    }
    md.push('\n');
}

/// With flutter: the mass model, and per layup and sweep the fiber angle that maximises the
/// lower of U_D and U_F.
fn flutter_section(md: &mut String, results: &[&CaseResult]) {
    let ok: Vec<&CaseResult> = results.iter().copied().filter(|r| r.error.is_none()).collect();
    let Some(f) = ok.iter().find_map(|r| r.flutter.as_ref()) else {
        return;
    };
    let _ = writeln!(
        md,
        "## Divergence and flutter
"
    );
    let _ = writeln!(
        md,
        "Flutter ({} method, {} at Mach {}, the {} lowest natural modes, lumped mass, density {:.6e} model units) \
         is wingdiv's extension: the thesis solves divergence only and gives the wing no mass. The generated \
         wing's mass model, by default (a study's `[model.thesis]` may change it): aluminum \
         `density_al_lb_in3` = 0.100 lb/in³ (skins, webs, caps, ribs), graphite/epoxy plies `density_ply_lb_in3` = \
         0.057 lb/in³, no non-structural mass (`nsm_skin_lb_in2` = 0). U_F is the lowest \
         velocity where a branch's damping g crosses zero (root-found between the listed velocities); \"none\" \
         means no crossing in the study's velocity range.\n",
        f.method,
        f.aero,
        f.mach,
        f.natural_hz.len(),
        f.density
    );
    let groups = crate::plots::flutter_groups(&ok);
    if groups.is_empty() {
        md.push('\n');
        return;
    }
    let _ = writeln!(
        md,
        "Per layup and sweep (baseline configuration): the fiber angle that maximises the lower of U_D and U_F, \
         with U_D and U_F there. The flutter analysis covers its velocity range only, so a wing without a \
         flutter crossing counts as fluttering at the range's top (\"> top\" where it does not diverge below it either).\n"
    );
    let _ = writeln!(
        md,
        "| layup | Λ (deg) | best θ (deg) | min(U_D, U_F) (ft/s) | U_D (ft/s) | U_F (ft/s) | f_F (Hz) | limited by |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|");
    for (_, text, sweep, at) in groups {
        // The flutter analysis covers its velocity range only: above its top a wing without
        // a crossing may still flutter, so the lower speed is at most the top there.
        let top = crate::plots::velocity_top_fts(&at).unwrap_or(f64::INFINITY);
        let lower = |r: &CaseResult| -> f64 {
            let d = r.speed_fts.unwrap_or(f64::INFINITY);
            let u = r.flutter_speed_fts.unwrap_or(top);
            d.min(u)
        };
        let best = at.iter().copied().max_by(|a, b| {
            lower(a)
                .total_cmp(&lower(b))
                .then(b.fiber_deg.unwrap_or(0.0).total_cmp(&a.fiber_deg.unwrap_or(0.0)))
        });
        let Some(r) = best else {
            continue;
        };
        let m = lower(r);
        let diverges_in_range = r.speed_fts.filter(|d| *d <= top);
        let limited = match (diverges_in_range, r.flutter_speed_fts) {
            (Some(d), Some(u)) if d <= u => "divergence",
            (Some(_), Some(_)) => "flutter",
            (Some(_), None) => "divergence",
            (None, Some(_)) => "flutter",
            (None, None) => "neither in range",
        };
        let opt = |x: Option<f64>, d: usize| x.map_or("none".to_string(), |v| fmt(v, d));
        let _ = writeln!(
            md,
            "| {text} | {} | {} | {} | {} | {} | {} | {limited} |",
            fmt(sweep, 0),
            r.fiber_deg.map_or("-".into(), |t| fmt(t, 0)),
            if limited == "neither in range" && top.is_finite() {
                format!("> {}", fmt(top, 0))
            } else if m.is_finite() {
                fmt(m, 1)
            } else {
                "-".into()
            },
            opt(r.speed_fts, 1),
            opt(r.flutter_speed_fts, 1),
            opt(r.flutter_hz, 2),
        );
    }
    md.push('\n');
}

fn claims_section(md: &mut String, claims: &[ClaimResult]) {
    let _ = writeln!(md, "## The thesis' claims\n");
    if claims.is_empty() {
        let _ = writeln!(md, "This study evaluates none of the thesis' claims.\n");
        return;
    }
    let holds = claims.iter().filter(|c| c.verdict == Verdict::Holds).count();
    let against = claims.iter().filter(|c| c.verdict == Verdict::DoesNotHold).count();
    let open = claims.len() - holds - against;
    let _ = writeln!(
        md,
        "Claims holding: {holds} of {}; not holding: {against}; not evaluated: {open}. The model is not \
         tuned to make any claim hold.\n",
        claims.len()
    );
    let _ = writeln!(md, "| claim | verdict |\n|---|---|");
    for c in claims {
        let _ = writeln!(md, "| {} | {} |", cell(&c.claim), verdict(c.verdict));
    }
    md.push('\n');
    for c in claims {
        let _ = writeln!(md, "### {}: {}\n", verdict(c.verdict), c.claim);
        if c.evidence.is_empty() {
            let _ = writeln!(md, "- (no numbers given)");
        }
        for line in &c.evidence {
            let _ = writeln!(md, "- {line}");
        }
        md.push('\n');
    }
}

fn verdict(v: Verdict) -> &'static str {
    match v {
        Verdict::Holds => "**holds**",
        Verdict::DoesNotHold => "**does not hold**",
        Verdict::NotEvaluated => "not evaluated",
    }
}

fn value_or_none(r: &CaseResult, v: Option<f64>, digits: usize) -> String {
    match (r.diverges, v) {
        (false, _) => "none".into(),
        (true, Some(x)) => fmt(x, digits),
        (true, None) => "-".into(),
    }
}

fn fmt(x: f64, digits: usize) -> String {
    format!("{x:.digits$}")
}

/// Text safe inside a Markdown table cell.
fn cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}
