//! `results.csv` and `results.json`: one row per case, in case order.
//!
//! CSV columns, in order:
//!
//! ```text
//! case, skin, skin_element, layup, sweep_deg, fiber_deg, aero, spline, symmetry, mach,
//! param_<key>...   (one per extra study parameter, keys sorted)
//! diverges, q, q_psi, speed_fts, speed, ratio,
//! flutter_speed, flutter_speed_fts, flutter_hz   (only when the study asks for flutter)
//! dq_psi_d_<name>, ...                            (with [output] sensitivities, by name;
//!                                                  with flutter also dflutter_hz_d_<name>
//!                                                  and dflutter_speed_d_<name>, all sorted)
//! root<i>_q, root<i>_imag, root<i>_kind ...   (i = 1.. the most roots any case reports)
//! error
//! ```
//!
//! `q` is in the model's pressure unit and `speed` in the study's speed unit (see `StudyInfo`).
//! A value that does not exist is an empty field: `fiber_deg` without fibers, `q`, `q_psi`,
//! `speed_fts`, `speed` where the wing does not diverge, `ratio` where either case of the ratio does
//! not diverge, the flutter columns where no flutter crossing lies in the velocity range (or
//! the flutter analysis failed: see `error`). Numbers use Rust's shortest round-trip form. Fields holding a comma, a quote
//! or a line break are quoted (RFC 4180). In the JSON the same absences are `null`.

use crate::{VizError, write_atomic};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use wingdiv_core::results::{CaseResult, ClaimResult, StudyInfo, dash};

/// The name of the CSV table.
pub const CSV_FILE: &str = "results.csv";
/// The name of the JSON table.
pub const JSON_FILE: &str = "results.json";

/// The CSV table of `results` (in the order given), header line first.
pub fn csv_string(results: &[&CaseResult]) -> String {
    let params: BTreeSet<&str> = results
        .iter()
        .flat_map(|r| r.params.keys().map(String::as_str))
        .collect();
    let n_roots = results.iter().map(|r| r.roots.len()).max().unwrap_or(0);
    // The flutter columns appear when the study asked for flutter: some case carries an
    // analysis (or failed in one).
    let flutter = results
        .iter()
        .any(|r| r.flutter.is_some() || r.error.as_deref().is_some_and(|e| e.starts_with("flutter")));
    // The sensitivity columns of `[output] sensitivities`, by name (every case carries every
    // requested name).
    let sensitivities: Vec<&str> = results
        .iter()
        .find(|r| !r.sensitivities.is_empty())
        .map(|r| r.sensitivities.keys().map(String::as_str).collect())
        .unwrap_or_default();
    let mut header: Vec<String> = [
        "case",
        "skin",
        "skin_element",
        "layup",
        "sweep_deg",
        "fiber_deg",
        "aero",
        "spline",
        "symmetry",
        "mach",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    header.extend(params.iter().map(|k| format!("param_{k}")));
    header.extend(
        ["diverges", "q", "q_psi", "speed_fts", "speed", "ratio"]
            .iter()
            .map(|s| s.to_string()),
    );
    if flutter {
        header.extend(["flutter_speed", "flutter_speed_fts", "flutter_hz"].map(String::from));
    }
    header.extend(sensitivities.iter().map(|s| s.to_string()));
    for i in 1..=n_roots {
        header.extend([format!("root{i}_q"), format!("root{i}_imag"), format!("root{i}_kind")]);
    }
    header.push("error".into());

    let mut out = String::new();
    push_row(&mut out, &header);
    for r in results {
        let mut row = vec![
            r.case.clone(),
            r.skin.to_string(),
            dash(&r.skin_element),
            dash(&r.layup),
            num(r.sweep_deg),
            opt(r.fiber_deg),
            r.aero.clone(),
            r.spline.to_string(),
            r.symmetry.to_string(),
            num(r.mach),
        ];
        row.extend(params.iter().map(|k| r.params.get(*k).cloned().unwrap_or_default()));
        row.extend([
            r.diverges.to_string(),
            opt(r.q),
            opt(r.q_psi),
            opt(r.speed_fts),
            opt(r.speed),
            opt(r.ratio),
        ]);
        if flutter {
            row.extend([opt(r.flutter_speed), opt(r.flutter_speed_fts), opt(r.flutter_hz)]);
        }
        row.extend(
            sensitivities
                .iter()
                .map(|s| opt(r.sensitivities.get(*s).copied().flatten())),
        );
        for i in 0..n_roots {
            match r.roots.get(i) {
                Some(root) => row.extend([num(root.q), num(root.imag), root.kind.to_string()]),
                None => row.extend([String::new(), String::new(), String::new()]),
            }
        }
        row.push(r.error.clone().unwrap_or_default());
        push_row(&mut out, &row);
    }
    out
}

/// The JSON document: `{"study": StudyInfo, "results": [CaseResult, ..], "claims": [..]}`.
pub fn json_string(
    info: &StudyInfo,
    results: &[&CaseResult],
    claims: &[ClaimResult],
) -> Result<String, serde_json::Error> {
    #[derive(serde::Serialize)]
    struct Doc<'a> {
        study: &'a StudyInfo,
        results: &'a [&'a CaseResult],
        claims: &'a [ClaimResult],
    }
    let mut s = serde_json::to_string_pretty(&Doc {
        study: info,
        results,
        claims,
    })?;
    s.push('\n');
    Ok(s)
}

/// Write `results.csv` into `dir`; returns its path.
pub fn write_csv(dir: &Path, results: &[&CaseResult]) -> Result<PathBuf, VizError> {
    let path = dir.join(CSV_FILE);
    write_atomic(&path, csv_string(results).as_bytes())?;
    Ok(path)
}

/// Write `results.json` into `dir`; returns its path.
pub fn write_json(
    dir: &Path,
    info: &StudyInfo,
    results: &[&CaseResult],
    claims: &[ClaimResult],
) -> Result<PathBuf, VizError> {
    let path = dir.join(JSON_FILE);
    let text = json_string(info, results, claims).map_err(|source| VizError::Json {
        path: path.clone(),
        source,
    })?;
    write_atomic(&path, text.as_bytes())?;
    Ok(path)
}

fn num(x: f64) -> String {
    format!("{x}")
}

fn opt(x: Option<f64>) -> String {
    x.map(num).unwrap_or_default()
}

fn push_row(out: &mut String, fields: &[String]) {
    for (i, f) in fields.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        if f.contains([',', '"', '\n', '\r']) {
            out.push('"');
            out.push_str(&f.replace('"', "\"\""));
            out.push('"');
        } else {
            out.push_str(f);
        }
    }
    out.push('\n');
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_with_commas_are_quoted() {
        let mut s = String::new();
        push_row(&mut s, &["a".into(), "b,c".into(), "say \"x\"".into(), String::new()]);
        assert_eq!(s, "a,\"b,c\",\"say \"\"x\"\"\",\n");
    }
}
