//! Case groups expanded into cases: full factorial or zipped.

use crate::file::{CaseGroup, opt_names, opt_numbers};
use crate::values::ply_lists as plies_of;
use crate::values::{Located, Ply, located, numbers};
use std::collections::BTreeMap;
use toml::Spanned;
use wingdiv_core::error::ErrorClass;
use wingdiv_core::results::{LayupKind, SkinElement, SkinKind, SplineKind, Symmetry, dash};

/// The numeric parameters a case's `params` may sweep for a source kind (empty: unknown
/// kind, checked later).
fn numeric_params(source: &str) -> Vec<String> {
    let table = match source {
        "thesis" | "deck" => crate::ModelSource::Thesis(crate::ThesisParams::default()).table(),
        "stick" => crate::ModelSource::Stick(crate::StickWing::default()).table(),
        _ => return Vec::new(),
    };
    table
        .iter()
        .filter(|(_, v)| v.is_float() || v.is_integer())
        .map(|(k, _)| k.clone())
        .collect()
}

/// The skin layup of a case.
#[derive(Debug, Clone, PartialEq)]
pub enum Layup {
    /// Aluminum skins (no fibers).
    Aluminum,
    /// Thesis case 1 (10 plies at θ) or case 2 (7 at θ, 90, +45, -45).
    Case(u32),
    /// An explicit ply list.
    Plies(Vec<Ply>),
}

impl Layup {
    /// `aluminum`/`composite` and `case1`/`case2`/`plies`/`-`.
    pub fn names(&self) -> (&'static str, &'static str) {
        match self {
            Layup::Aluminum => ("aluminum", "-"),
            Layup::Case(1) => ("composite", "case1"),
            Layup::Case(_) => ("composite", "case2"),
            Layup::Plies(_) => ("composite", "plies"),
        }
    }

    /// The skin and layup of the results ([`Layup::names`] as types).
    pub fn kinds(&self) -> (SkinKind, Option<LayupKind>) {
        match self {
            Layup::Aluminum => (SkinKind::Aluminum, None),
            Layup::Case(1) => (SkinKind::Composite, Some(LayupKind::Case1)),
            Layup::Case(_) => (SkinKind::Composite, Some(LayupKind::Case2)),
            Layup::Plies(_) => (SkinKind::Composite, Some(LayupKind::Plies)),
        }
    }

    /// Ply angles at fiber angle θ (None for aluminum).
    pub fn angles(&self, theta_deg: f64) -> Option<Vec<f64>> {
        match self {
            Layup::Aluminum => None,
            Layup::Case(c) => Some(wingdiv_core::generate::bannerman::layup(*c, theta_deg)),
            Layup::Plies(p) => Some(p.iter().map(|p| p.angle(theta_deg)).collect()),
        }
    }
}

/// One case of a study, before it runs.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseSpec {
    /// Position in the study.
    pub index: usize,
    /// Unique label.
    pub label: String,
    /// Layup.
    pub layup: Layup,
    /// Forward sweep (deg).
    pub sweep_deg: f64,
    /// Fiber angle (deg), None for aluminum and non-generated sources.
    pub fiber_deg: Option<f64>,
    /// The generated wing's skin element (`None` for a deck or stick-wing source).
    pub skin_element: Option<SkinElement>,
    /// Aero model name, one of the registry's (checked when the study file is read).
    pub aero: String,
    /// `indirect`, `direct` or `surface` (`rigid-chord` for a stick wing).
    pub spline: SplineKind,
    /// `none`, `sym` or `anti`.
    pub symmetry: Symmetry,
    /// Mach number.
    pub mach: f64,
    /// Model parameters set by the case.
    pub params: BTreeMap<String, f64>,
    /// Whether the case solves flutter when the study asks for it (its group's `flutter`,
    /// default true).
    pub flutter: bool,
    /// The fiber angle per spanwise region of the skin (deg; empty: `fiber_deg` everywhere):
    /// the bays split into `len()` equal runs from the root, each with the layup at its own
    /// angle. Set by `wingdiv optimize` (per-region designs), not by study files.
    pub region_fiber_deg: Vec<f64>,
}

/// The region (0-based) of bay `k` among `n_bays` bays split into `n` equal runs from the root.
pub fn region_of(k: usize, n_bays: usize, n: usize) -> usize {
    (k * n / n_bays.max(1)).min(n.saturating_sub(1))
}

/// Label text of a number (integers without a decimal point).
pub fn fmt_num(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e15 {
        format!("{}", x as i64)
    } else {
        format!("{x}")
    }
}

impl CaseSpec {
    /// The case as text for the study fingerprint: every field, in the form the fingerprint
    /// has always had (`skin_element: "cquad2"`, ...), so recordings of earlier runs resume.
    pub fn fingerprint_text(&self) -> String {
        format!(
            "CaseSpec {{ index: {:?}, label: {:?}, layup: {:?}, sweep_deg: {:?}, fiber_deg: {:?}, skin_element: {:?}, \
             aero: {:?}, spline: {:?}, symmetry: {:?}, mach: {:?}, params: {:?} }}",
            self.index,
            self.label,
            self.layup,
            self.sweep_deg,
            self.fiber_deg,
            dash(&self.skin_element),
            self.aero,
            self.spline.name(),
            self.symmetry.name(),
            self.mach,
            self.params
        ) + if self.flutter { "" } else { " flutter: false" }
            + &if self.region_fiber_deg.is_empty() {
                String::new()
            } else {
                format!(" region_fiber_deg: {:?}", self.region_fiber_deg)
            }
    }

    /// The generated wing's skin of this case: its layup at its fiber angle, or at each
    /// region's angle bay by bay (`n_bays` bays).
    pub fn skin(&self, n_bays: usize) -> wingdiv_core::generate::bannerman::Skin {
        use wingdiv_core::generate::bannerman::Skin;
        let theta = self.fiber_deg.unwrap_or(0.0);
        let Some(uniform) = self.layup.angles(theta) else {
            return Skin::Aluminum;
        };
        let n = self.region_fiber_deg.len();
        if n == 0 {
            return Skin::Plies(uniform);
        }
        Skin::Bays(
            (0..n_bays)
                .map(|k| {
                    self.layup
                        .angles(self.region_fiber_deg[region_of(k, n_bays, n)])
                        .unwrap_or_else(|| uniform.clone())
                })
                .collect(),
        )
    }

    fn make_label(&self, source: &str) -> String {
        let (skin, layup) = self.layup.names();
        let mut s = match (source, &self.layup) {
            ("thesis", Layup::Aluminum) => skin.to_string(),
            ("thesis", Layup::Plies(p)) => {
                format!("plies[{}]", p.iter().map(|p| p.text()).collect::<Vec<_>>().join(","))
            }
            ("thesis", _) => layup.to_string(),
            (s, _) => s.to_string(),
        };
        s.push_str(&format!("-L{}", fmt_num(self.sweep_deg)));
        if let Some(t) = self.fiber_deg {
            s.push_str(&format!("-th{}", fmt_num(t)));
        }
        if source == "thesis" {
            s.push_str(&format!("-{}", dash(&self.skin_element)));
        }
        s.push_str(&format!("-{}-{}-{}", self.aero, self.spline, self.symmetry));
        if self.mach != 0.0 {
            s.push_str(&format!("-M{}", fmt_num(self.mach)));
        }
        for (k, v) in &self.params {
            s.push_str(&format!("-{k}={}", fmt_num(*v)));
        }
        s
    }
}

/// The splines a source kind takes.
pub fn splines_for(source: &str) -> &'static [SplineKind] {
    match source {
        "stick" => &[SplineKind::RigidChord],
        _ => &[SplineKind::Indirect, SplineKind::Direct, SplineKind::Surface],
    }
}

/// The cases of one group (indices and labels are set by the caller).
pub fn expand_group(g: &Spanned<CaseGroup>, source: &str, aero_names: &[&str]) -> Result<Vec<CaseSpec>, Vec<Located>> {
    let at = g.span().start;
    let g = g.get_ref();
    let mut errors = Vec::new();
    let mut take = |r: Result<Vec<String>, Located>| {
        r.unwrap_or_else(|e| {
            errors.push(e);
            Vec::new()
        })
    };
    let generated = source == "thesis";
    let layups_default = if generated { "case1" } else { "-" };
    let layup_names: &[&str] = if generated {
        &["aluminum", "case1", "case2", "plies"]
    } else {
        &["-"]
    };
    let layups = take(opt_names("layup", &g.layup, layup_names, layups_default));
    let skin_elements = take(opt_names(
        "skin_element",
        &g.skin_element,
        if generated { &["cquad2", "cquad4"] } else { &["-"] },
        if generated { "cquad2" } else { "-" },
    ));
    let aeros = take(opt_names("aero", &g.aero, aero_names, "thesis-lattice"));
    let default_spline = if source == "stick" { "rigid-chord" } else { "indirect" };
    let spline_names: Vec<&str> = splines_for(source).iter().map(|s| s.name()).collect();
    let spline_list: Vec<SplineKind> = take(opt_names("spline", &g.spline, &spline_names, default_spline))
        .iter()
        .filter_map(|s| SplineKind::parse(s))
        .collect();
    let symmetries: Vec<Symmetry> = take(opt_names("symmetry", &g.symmetry, &["none", "sym", "anti"], "none"))
        .iter()
        .filter_map(|s| Symmetry::parse(s).ok())
        .collect();
    let mut takef = |r: Result<Vec<f64>, Located>| {
        r.unwrap_or_else(|e| {
            errors.push(e);
            Vec::new()
        })
    };
    let sweeps = takef(opt_numbers("sweep_deg", &g.sweep_deg, 0.0));
    let fibers = takef(opt_numbers("fiber_deg", &g.fiber_deg, 0.0));
    let machs = takef(opt_numbers("mach", &g.mach, 0.0));
    for s in &sweeps {
        if s.is_nan() || s.abs() >= 80.0 {
            errors.push(located(
                g.sweep_deg.as_ref().map_or(at, |v| v.span().start),
                crate::values::value_class(*s),
                format!("sweep_deg = {s}: expected -80 < sweep < 80 degrees"),
            ));
        }
    }
    for m in &machs {
        if !(0.0..1.0).contains(m) {
            errors.push(located(
                g.mach.as_ref().map_or(at, |v| v.span().start),
                crate::values::value_class(*m),
                format!("mach = {m}: expected 0 <= Mach < 1 (subsonic steady aerodynamics)"),
            ));
        }
    }
    let plies = match &g.plies {
        Some(p) => plies_of("plies", p).unwrap_or_else(|e| {
            errors.push(e);
            Vec::new()
        }),
        None => Vec::new(),
    };
    if layups.iter().any(|l| l == "plies") && g.plies.is_none() {
        errors.push(located(
            at,
            ErrorClass::Missing,
            "layup = \"plies\" needs a `plies` list in the same [[cases]] group",
        ));
    }
    if g.plies.is_some() && !layups.iter().any(|l| l == "plies") {
        errors.push(located(
            g.plies.as_ref().map_or(at, |p| p.span().start),
            ErrorClass::Range,
            "plies is given but no layup is \"plies\"; add layup = \"plies\"",
        ));
    }
    let mut params: Vec<(String, Vec<f64>)> = Vec::new();
    let known = numeric_params(source);
    for (k, v) in &g.params {
        if !known.is_empty() && !known.contains(k) {
            errors.push(located(
                v.span().start,
                ErrorClass::UnknownKey,
                format!(
                    "params.{k}: not a numeric parameter of the {source} source; expected one of {}",
                    known.join(", ")
                ),
            ));
            continue;
        }
        match numbers(&format!("params.{k}"), v) {
            Ok(x) => params.push((k.clone(), x)),
            Err(e) => errors.push(e),
        }
    }
    let zip = match &g.combine {
        None => false,
        Some(c) => match c.get_ref().as_str() {
            "factorial" => false,
            "zip" => true,
            o => {
                errors.push(located(
                    c.span().start,
                    ErrorClass::Range,
                    format!("combine = \"{o}\": expected \"factorial\" or \"zip\""),
                ));
                false
            }
        },
    };
    if !errors.is_empty() {
        return Err(errors);
    }
    // Layups: each name; "plies" expands to every ply list.
    let mut layup_values: Vec<Layup> = Vec::new();
    for l in &layups {
        match l.as_str() {
            "aluminum" => layup_values.push(Layup::Aluminum),
            "case1" => layup_values.push(Layup::Case(1)),
            "case2" => layup_values.push(Layup::Case(2)),
            "plies" => layup_values.extend(plies.iter().cloned().map(Layup::Plies)),
            _ => layup_values.push(Layup::Aluminum),
        }
    }
    // Dimensions in a fixed order (the output order).
    let dims: Vec<usize> = {
        let mut d = vec![
            layup_values.len(),
            skin_elements.len(),
            aeros.len(),
            spline_list.len(),
            symmetries.len(),
            machs.len(),
            sweeps.len(),
            fibers.len(),
        ];
        d.extend(params.iter().map(|p| p.1.len()));
        d
    };
    let combos: Vec<Vec<usize>> = if zip {
        let n = dims.iter().copied().max().unwrap_or(1);
        if let Some(bad) = dims.iter().find(|&&d| d != 1 && d != n) {
            return Err(vec![located(
                at,
                ErrorClass::Range,
                format!(
                    "combine = \"zip\": every list must have the same length (or one value); found lengths {n} and {bad}"
                ),
            )]);
        }
        (0..n)
            .map(|k| dims.iter().map(|&d| if d == 1 { 0 } else { k }).collect())
            .collect()
    } else {
        let total: usize = dims.iter().product();
        if total > 1_000_000 {
            return Err(vec![located(
                at,
                ErrorClass::Resource,
                format!("the group expands to {total} cases; at most 1000000"),
            )]);
        }
        let mut out = Vec::with_capacity(total);
        for mut k in 0..total {
            let mut idx = vec![0; dims.len()];
            for j in (0..dims.len()).rev() {
                idx[j] = k % dims[j];
                k /= dims[j];
            }
            out.push(idx);
        }
        out
    };
    let mut cases = Vec::with_capacity(combos.len());
    for idx in combos {
        let layup = layup_values[idx[0]].clone();
        let fiber_deg = match (&layup, generated) {
            (Layup::Aluminum, _) | (_, false) => None,
            _ => Some(fibers[idx[7]]),
        };
        cases.push(CaseSpec {
            index: 0,
            label: String::new(),
            layup,
            sweep_deg: sweeps[idx[6]],
            fiber_deg,
            skin_element: SkinElement::parse(&skin_elements[idx[1]]),
            aero: aeros[idx[2]].clone(),
            spline: spline_list[idx[3]],
            symmetry: symmetries[idx[4]],
            mach: machs[idx[5]],
            params: params
                .iter()
                .enumerate()
                .map(|(j, (k, v))| (k.clone(), v[idx[8 + j]]))
                .collect(),
            flutter: g.flutter.as_ref().is_none_or(|f| *f.get_ref()),
            region_fiber_deg: Vec::new(),
        });
    }
    Ok(cases)
}

/// Number the cases, label them and drop repeats (an aluminum case swept over θ is one case).
pub fn finish(cases: Vec<CaseSpec>, source: &str) -> Vec<CaseSpec> {
    let mut seen = std::collections::BTreeSet::new();
    let mut out = Vec::with_capacity(cases.len());
    for mut c in cases {
        c.label = c.make_label(source);
        if seen.insert(c.label.clone()) {
            c.index = out.len();
            out.push(c);
        }
    }
    out
}
