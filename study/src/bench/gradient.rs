//! The gradient case (issue 17's speed target): `dq_D/dp` for 100 parameters on a
//! 100,000-DOF wing against one divergence analysis of the same wing, through the study's
//! own path (`run_case`).
//!
//! ```text
//!   wing      the thesis wing with 100 bays (6 in the thesis), 2 elements per bay along the
//!             span and 40 across the chord, case-1 CQUAD2 skins (ten plies at θ = 20 deg),
//!             30 deg forward sweep: 98,892 DOFs
//!   lattice   the thesis lattice (one strip per bay, two boxes across the chord: 200 boxes),
//!             the indirect spline
//!   params    fiber_deg_r<j>_of_100, j = 1 .. 100: each bay's own fiber angle (the
//!             per-region design variables of `wingdiv optimize`)
//!   analysis  the case without sensitivities: structure (generation, assembly,
//!             factorisation), spline, influence matrix, roots
//!   gradient  the same case with the 100 sensitivities, less the analysis: the left
//!             eigenvector, two solves, the probe wing and every skin element's exact angle
//!             derivative (built once, shared by the parameters)
//! ```

use super::rows::GradientRow;
use super::usage;
use crate::Study;
use crate::jobs::JobError;
use std::path::Path;
use std::time::Instant;

/// The size of the gradient case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GradientSize {
    /// Bays (each one region: one parameter).
    pub n_bays: u32,
    /// Elements per bay along the span.
    pub span_subdiv: u32,
    /// Elements across the chord.
    pub chord_subdiv: u32,
}

impl GradientSize {
    /// The issue's size: 100 bays x 2 along the span x 40 across (98,892 DOFs), 100 parameters.
    pub const TARGET: GradientSize = GradientSize {
        n_bays: 100,
        span_subdiv: 2,
        chord_subdiv: 40,
    };
    /// A small size for `--quick` and the tests: 10 bays x 1 x 4, 10 parameters.
    pub const QUICK: GradientSize = GradientSize {
        n_bays: 10,
        span_subdiv: 1,
        chord_subdiv: 4,
    };
}

/// The study text of a size, with or without the sensitivities.
pub fn study_text(z: &GradientSize, sensitivities: bool) -> String {
    let names: Vec<String> = (1..=z.n_bays)
        .map(|j| format!("\"fiber_deg_r{j}_of_{}\"", z.n_bays))
        .collect();
    format!(
        r#"name = "bench-gradient"
[model]
source = "thesis"
[model.thesis]
n_bays = {n}
span_subdiv = {s}
chord_subdiv = {c}
[flight]
density = 0.002377
density_unit = "slug/ft3"
units = "in-lbf-s"
speed_unit = "ft/s"
[output]
sinks = ["tables"]
sensitivities = [{names}]
[aero_settings]
thesis-lattice = {{ aligned_limit = true }}
[[cases]]
layup = "case1"
skin_element = "cquad2"
sweep_deg = 30
fiber_deg = 20
"#,
        n = z.n_bays,
        s = z.span_subdiv,
        c = z.chord_subdiv,
        names = if sensitivities { names.join(", ") } else { String::new() },
    )
}

/// Run the case of size `z` in this process: the analysis and the analysis with the
/// gradient, each twice (alternating; the faster of each kept).
pub fn run(z: &GradientSize) -> Result<GradientRow, JobError> {
    let plain = Study::parse(&study_text(z, false), "<bench gradient>", Path::new("."))?;
    let with = Study::parse(&study_text(z, true), "<bench gradient>", Path::new("."))?;
    let c = plain
        .cases
        .first()
        .ok_or_else(|| usage("bench gradient: the study has no case".into()))?;
    let dofs = {
        let (model, _, _) = crate::case_model(&plain, c).map_err(usage)?;
        6 * model.model.nodes.len()
    };
    // each twice, alternating, the faster kept: the first run of a process pays its one-time
    // costs (the thread pool, the element registry, first-touch pages)
    let timed = |s: &Study| {
        let t = Instant::now();
        let r = crate::run_case(s, c);
        (r, t.elapsed().as_secs_f64())
    };
    let (a, a1) = timed(&plain);
    let (g, g1) = timed(&with);
    let (_, a2) = timed(&plain);
    let (_, g2) = timed(&with);
    let (analysis_s, with_s) = (a1.min(a2), g1.min(g2));
    for r in [&a, &g] {
        if let Some(e) = &r.error {
            return Err(usage(format!("bench gradient: {e}")));
        }
    }
    let values: Vec<f64> = g.sensitivities.values().flatten().copied().collect();
    if values.len() != z.n_bays as usize {
        return Err(usage(format!(
            "bench gradient: {} of {} derivatives ({:?})",
            values.len(),
            z.n_bays,
            g.sensitivity_note
        )));
    }
    let gradient_s = (with_s - analysis_s).max(0.0);
    Ok(GradientRow {
        n_bays: z.n_bays,
        span_subdiv: z.span_subdiv,
        chord_subdiv: z.chord_subdiv,
        dofs,
        params: values.len(),
        threads: super::threads(),
        analysis_s,
        with_gradient_s: with_s,
        gradient_s,
        ratio: gradient_s / analysis_s,
        q_psi: a.q_psi,
        sum_dq_psi_d_fiber_deg: values.iter().sum(),
    })
}

/// A one-line summary of the row.
pub fn line(v: &GradientRow) -> String {
    format!(
        "gradient bays={} dofs={} params={}: analysis {:.2} s, with the gradient {:.2} s: gradient {:.2} s = {:.2} \
         analyses; q_D {} psi",
        v.n_bays,
        v.dofs,
        v.params,
        v.analysis_s,
        v.with_gradient_s,
        v.gradient_s,
        v.ratio,
        v.q_psi.map_or("none".into(), |q| format!("{q:.4}"))
    )
}

/// The report section: the row, and the verdict on the target (3 analyses) at its size.
pub(crate) fn text(v: Option<&GradientRow>) -> String {
    let Some(r) = v else {
        return "Not run in this report (`wingdiv bench --only gradient` adds it).\n".into();
    };
    let mut md = String::from(
        "| bays | DOFs | parameters | threads | analysis (s) | with the gradient (s) | gradient (s) | gradient / \
         analysis |\n|---|---|---|---|---|---|---|---|\n",
    );
    md += &format!(
        "| {} | {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.2} |\n",
        r.n_bays, r.dofs, r.params, r.threads, r.analysis_s, r.with_gradient_s, r.gradient_s, r.ratio
    );
    let t = GradientSize::TARGET;
    let target = (r.n_bays, r.span_subdiv, r.chord_subdiv) == (t.n_bays, t.span_subdiv, t.chord_subdiv);
    if target {
        md += &if r.ratio <= 3.0 {
            format!(
                "\n- Gradient of q_D in {} parameters in {:.2} analyses: target (3) met.\n",
                r.params, r.ratio
            )
        } else {
            format!(
                "\n- Gradient of q_D in {} parameters in {:.2} analyses: target (3) missed.\n",
                r.params, r.ratio
            )
        };
    } else {
        md += "\n- A small size (`--quick`): no verdict on the target.\n";
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;
    // the element types and aero models register themselves when linked
    use wingdiv_elements as _;
    use wingdiv_plugins as _;

    /// The quick size runs both analyses: one derivative per bay, the row as stated, and a
    /// row that bench.json reads back.
    #[test]
    fn quick_size_runs() {
        let row = run(&GradientSize::QUICK).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!((row.params, row.n_bays), (10, 10));
        assert!(row.dofs > 0 && row.analysis_s > 0.0 && row.q_psi.is_some(), "{row:?}");
        let back: GradientRow = serde_json::from_str(&serde_json::to_string(&row).expect("json")).expect("read back");
        assert_eq!(
            (back.dofs, back.params, back.n_bays),
            (row.dofs, row.params, row.n_bays)
        );
        assert!(line(&row).starts_with("gradient bays=10 "), "{}", line(&row));
    }
}
