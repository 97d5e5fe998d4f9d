//! Bulk-data writer round trips: model -> deck text -> reader -> model, in small, large and
//! free field.
//!
//! Source: every committed deck `tests/data/nastran/*.bdf` (NASTRAN-95/MYSTRAN reference
//! decks), the pyNastran-written mixed-format deck `tests/data/pynastran/mixed.bdf` (CORD2R
//! chain, CP/CD/PS, MAT8, PCOMP, MPC, enforced SPC, LOAD, PARAM) and the generated thesis
//! wing (`BannermanWing`: the default aluminum CQUAD4 wing and a composite one, thesis layup
//! case 2 at theta 25 deg, 10 stacked CQUAD2 plies, 30 deg forward sweep).
//!
//! Checked: the re-read model equals the original entity by entity (nodes with CP/CD/PS,
//! coordinate systems, materials, properties, elements, SPCs, MPCs, loads, params, other
//! cards), the case control is the same, and every static subcase has the same solution.
//!
//! Reference and tolerance: the original model itself.
//! - Free field writes the shortest text that reads back to the same f64: every real must be
//!   bit-identical, and so must the static solution (same numbers in, same arithmetic).
//! - Small field (8 columns) holds 7 significant digits for 0.1 <= |x| < 1e7 (6 if negative),
//!   fewer in exponent form (`1.2345-5`: 5; `-.1234-9`: 4; `-1.23+10`: 3); large field (16
//!   columns) holds 15 (14 negative), 10 to 13 in exponent form. Each real must agree with the original to
//!   one unit in the last digit its field can hold (`field_unit`); the measured largest
//!   relative change is printed. Most committed-deck values were written in 8 columns
//!   already and come back exactly.
//! - Static solutions from a small/large-field model differ from the original's because the
//!   input was rounded, measured as the largest change over the largest displacement of the
//!   same kind (translations, rotations). Small field: asserted to 2e-5; measured 7.1e-7 at
//!   worst (the swept composite wing, its sin/cos geometry and ply angles rounded to 7
//!   digits, values changed by up to 3e-6), 1e-9 to 8e-8 elsewhere. Large field: asserted
//!   to 1e-11; measured 4e-12 at worst: values change by 3.5e-16 (one unit in the 16th digit
//!   of e.g. G = E/2(1+nu)), and such a change moves the solution's own round-off,
//!   cond(K) * eps ~ 1e-12 for the wings. Free field: bit-identical (measured 0).
//!
//! Also here: the decks under `tests/data/pynastran/written/` (each case in each format,
//! read by pyNastran in `tools/reference/pynastran_check.py`) must be what the writer
//! produces today. `WINGDIV_WRITE_DECKS=1 cargo test -p wingdiv_tests --test bdf_roundtrip`
//! rewrites them.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use wingdiv_core::bulk::{CaseControl, Deck, FieldFormat, LoadedDeck, ReadOptions, Requests, write_deck};
use wingdiv_core::generate::bannerman::{BannermanWing, Skin, SkinElement, layup};
use wingdiv_core::{Card, Displacements, Dof, Field, Load, Material, Model, Source};
use wingdiv_elements as _;
use wingdiv_tests::{data_dir, load_deck, solve_deck};

const FORMATS: [(FieldFormat, &str); 3] = [
    (FieldFormat::Small, "small"),
    (FieldFormat::Large, "large"),
    (FieldFormat::Free, "free"),
];

/// A model with its deck (executive and case control).
struct Case {
    name: String,
    loaded: LoadedDeck,
}

fn thesis(name: &str, wing: BannermanWing) -> Case {
    let model = wing.model().unwrap_or_else(|e| panic!("{name}: {e}"));
    let mut case = CaseControl::default();
    case.global = Requests {
        spc: Some(1),
        title: Some(format!("WINGDIV THESIS WING {}", name.to_uppercase())),
        outputs: vec!["DISP = ALL".into()],
        ..Default::default()
    };
    case.subcases = (1..=12u32)
        .map(|k| {
            let mut r = case.global.clone();
            r.load = Some(k);
            r.label = Some(format!("UNIT FZ, LOAD SET {k}"));
            (k, r)
        })
        .collect();
    let deck = Deck {
        executive: vec![("SOL 101".into(), Source::generated("<test>"))],
        sol: Some("101".into()),
        case,
        ..Default::default()
    };
    Case {
        name: name.into(),
        loaded: LoadedDeck {
            deck,
            aero: std::sync::Arc::new(wingdiv_core::aerodata::AeroData::from_model(&model).expect("aero cards")),
            model: model.build().expect("a valid generated wing"),
            unknown: BTreeMap::new(),
            warnings: Vec::new(),
        },
    }
}

/// Every case: committed decks (sorted), the pyNastran mixed deck, two thesis wings.
fn cases() -> Vec<Case> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(data_dir().join("nastran"))
        .unwrap_or_else(|e| panic!("tests/data/nastran: {e}"))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "bdf"))
        .collect();
    paths.sort();
    paths.push(data_dir().join("pynastran/mixed.bdf"));
    let mut out: Vec<Case> = paths
        .iter()
        .map(|p| Case {
            name: p
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
            loaded: load_deck(p),
        })
        .collect();
    out.push(thesis("thesis_default", BannermanWing::default()));
    out.push(thesis(
        "thesis_comp_quad2_case2_th25_sweep30",
        BannermanWing {
            sweep_deg: 30.0,
            skin: Skin::Plies(layup(2, 25.0)),
            skin_element: SkinElement::Cquad2,
            mass: false,
        },
    ));
    out
}

fn written(case: &Case, format: FieldFormat) -> String {
    let exec: Vec<String> = case.loaded.deck.executive.iter().map(|(l, _)| l.clone()).collect();
    let mut buf = Vec::new();
    write_deck(
        &exec,
        &case.loaded.deck.case,
        &case.loaded.model,
        &case.loaded.deck.raw,
        format,
        &mut buf,
    )
    .unwrap_or_else(|e| panic!("{}: {e}", case.name));
    String::from_utf8(buf).unwrap_or_else(|e| panic!("{}: {e}", case.name))
}

fn reread(text: &str, path: &Path) -> LoadedDeck {
    let deck = Deck::parse(text, path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    deck.into_model(ReadOptions { strict: true })
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// One unit in the last significant digit a field of `width` characters can hold for `v`
/// (the better of the fixed form `-.123456`/`1234567.` and the exponent form `1.2345-5`).
fn field_unit(v: f64, width: i32) -> f64 {
    if v == 0.0 {
        return 0.0;
    }
    let neg = i32::from(v < 0.0);
    let e = v.abs().log10().floor() as i32;
    let fixed = if e >= 0 {
        if e + 2 + neg <= width { width - 1 - neg } else { 0 }
    } else {
        width - neg + e
    };
    let exp_digits = (e.unsigned_abs().max(1) as f64).log10().floor() as i32 + 1;
    let digits = fixed.max(width - 2 - neg - exp_digits);
    10f64.powi(e - digits + 1)
}

/// Entity-by-entity comparison, collecting every difference.
struct Compare {
    format: FieldFormat,
    max_rel: f64,
    reals: usize,
    errors: Vec<String>,
}

impl Compare {
    fn real(&mut self, what: &str, a: f64, b: f64) {
        self.reals += 1;
        if a != 0.0 {
            self.max_rel = self.max_rel.max((a - b).abs() / a.abs());
        }
        let ok = match self.format {
            FieldFormat::Free => a.to_bits() == b.to_bits() || (a == 0.0 && b == 0.0),
            FieldFormat::Small => (a - b).abs() <= field_unit(a, 8),
            FieldFormat::Large => (a - b).abs() <= field_unit(a, 16),
        };
        if !ok {
            self.errors.push(format!("{what}: {a:e} became {b:e}"));
        }
    }

    fn reals(&mut self, what: &str, a: &[f64], b: &[f64]) {
        for (k, (x, y)) in a.iter().zip(b).enumerate() {
            self.real(&format!("{what}[{k}]"), *x, *y);
        }
    }

    fn same<T: PartialEq + std::fmt::Debug>(&mut self, what: &str, a: T, b: T) {
        if a != b {
            self.errors.push(format!("{what}: {a:?} became {b:?}"));
        }
    }

    fn card(&mut self, what: &str, a: &Card, b: &Card) {
        self.same(&format!("{what} name"), &a.name, &b.name);
        let trim = |c: &Card| {
            let mut f = c.fields.clone();
            while matches!(f.last(), Some(Field::Blank)) {
                f.pop();
            }
            f
        };
        let (fa, fb) = (trim(a), trim(b));
        self.same(&format!("{what} field count"), fa.len(), fb.len());
        for (k, (x, y)) in fa.iter().zip(&fb).enumerate() {
            match (x, y) {
                (Field::Real(x), Field::Real(y)) => self.real(&format!("{what} field {}", k + 1), *x, *y),
                _ => self.same(&format!("{what} field {}", k + 1), x, y),
            }
        }
    }

    fn material(&mut self, what: &str, a: &Material, b: &Material) {
        match (a, b) {
            (
                Material::Mat1 { e, g, nu, rho },
                Material::Mat1 {
                    e: e2,
                    g: g2,
                    nu: nu2,
                    rho: rho2,
                },
            ) => self.reals(what, &[*e, *g, *nu, *rho], &[*e2, *g2, *nu2, *rho2]),
            (Material::Mat2 { g, rho }, Material::Mat2 { g: g2, rho: rho2 }) => {
                self.reals(what, g, g2);
                self.real(what, *rho, *rho2);
            }
            (
                Material::Mat8 {
                    e1,
                    e2,
                    nu12,
                    g12,
                    g1z,
                    g2z,
                    rho,
                },
                Material::Mat8 {
                    e1: a1,
                    e2: a2,
                    nu12: a3,
                    g12: a4,
                    g1z: a5,
                    g2z: a6,
                    rho: a7,
                },
            ) => self.reals(
                what,
                &[*e1, *e2, *nu12, *g12, *g1z, *g2z, *rho],
                &[*a1, *a2, *a3, *a4, *a5, *a6, *a7],
            ),
            _ => self.errors.push(format!("{what}: {a:?} became {b:?}")),
        }
    }

    fn models(&mut self, a: &Model, b: &Model) {
        self.same("node ids", a.nodes.keys().collect::<Vec<_>>(), b.nodes.keys().collect());
        for (id, n) in &a.nodes {
            let Some(m) = b.nodes.get(id) else { continue };
            let w = format!("GRID {}", id.0);
            self.same(&format!("{w} CP/CD/PS"), (n.cp, n.cd, n.ps), (m.cp, m.cd, m.ps));
            self.reals(&format!("{w} X"), &n.x, &m.x);
        }
        self.same(
            "coord ids",
            a.coords.keys().collect::<Vec<_>>(),
            b.coords.keys().collect(),
        );
        for (id, c) in &a.coords {
            let Some(d) = b.coords.get(id) else { continue };
            let w = format!("CORD2R {}", id.0);
            self.same(&format!("{w} RID"), c.rid, d.rid);
            self.reals(&format!("{w} A"), &c.a, &d.a);
            self.reals(&format!("{w} B"), &c.b, &d.b);
            self.reals(&format!("{w} C"), &c.c, &d.c);
        }
        self.same(
            "material ids",
            a.materials.keys().collect::<Vec<_>>(),
            b.materials.keys().collect(),
        );
        for (id, (m, _)) in &a.materials {
            if let Some((n, _)) = b.materials.get(id) {
                self.material(&format!("material {}", id.0), m, n);
            }
        }
        self.same(
            "property ids",
            a.properties.keys().collect::<Vec<_>>(),
            b.properties.keys().collect(),
        );
        for (id, p) in &a.properties {
            if let Some(q) = b.properties.get(id) {
                self.card(&format!("property {}", id.0), p, q);
            }
        }
        self.same(
            "element ids",
            a.elements.keys().collect::<Vec<_>>(),
            b.elements.keys().collect(),
        );
        for (id, p) in &a.elements {
            if let Some(q) = b.elements.get(id) {
                self.card(&format!("element {}", id.0), p, q);
            }
        }
        // SPCs: the writer orders them by set (SPC1 groups); compare as sorted lists.
        let spcs = |m: &Model| {
            let mut v: Vec<_> = m
                .spcs
                .iter()
                .map(|s| (s.set, s.node, s.dofs.to_string(), s.value))
                .collect();
            v.sort_by(|x, y| (x.0, x.1, &x.2).cmp(&(y.0, y.1, &y.2)));
            v
        };
        let (sa, sb) = (spcs(a), spcs(b));
        self.same("SPC count", sa.len(), sb.len());
        for (x, y) in sa.iter().zip(&sb) {
            let w = format!("SPC set {} {}", x.0, x.1);
            self.same(&w, (x.0, x.1, &x.2), (y.0, y.1, &y.2));
            self.real(&format!("{w} value"), x.3, y.3);
        }
        let (mut ma, mut mb): (Vec<_>, Vec<_>) = (a.mpcs.iter().collect(), b.mpcs.iter().collect());
        ma.sort_by_key(|m| m.set);
        mb.sort_by_key(|m| m.set);
        self.same("MPC count", ma.len(), mb.len());
        for (k, (x, y)) in ma.iter().zip(&mb).enumerate() {
            let w = format!("MPC {k} (set {})", x.set);
            self.same(&format!("{w} set"), x.set, y.set);
            self.same(&format!("{w} terms"), x.terms.len(), y.terms.len());
            for (s, t) in x.terms.iter().zip(&y.terms) {
                self.same(&format!("{w} term"), (s.node, s.dof), (t.node, t.dof));
                self.real(&format!("{w} coefficient"), s.coef, t.coef);
            }
        }
        self.same(
            "load sets",
            a.loads.keys().collect::<Vec<_>>(),
            b.loads.keys().collect(),
        );
        for (set, la) in &a.loads {
            let Some(lb) = b.loads.get(set) else { continue };
            self.same(&format!("load set {set} entries"), la.len(), lb.len());
            for (x, y) in la.iter().zip(lb) {
                let w = format!("load set {set}");
                match (x, y) {
                    (
                        Load::Nodal {
                            node,
                            cid,
                            moment,
                            vector,
                            ..
                        },
                        Load::Nodal {
                            node: n2,
                            cid: c2,
                            moment: m2,
                            vector: v2,
                            ..
                        },
                    ) => {
                        self.same(&w, (node, cid, moment), (n2, c2, m2));
                        self.reals(&format!("{w} vector"), vector, v2);
                    }
                    (
                        Load::Combination { scale, parts, .. },
                        Load::Combination {
                            scale: s2, parts: p2, ..
                        },
                    ) => {
                        self.real(&format!("{w} scale"), *scale, *s2);
                        self.same(&format!("{w} parts"), parts.len(), p2.len());
                        for ((f, l), (g, m)) in parts.iter().zip(p2) {
                            self.same(&format!("{w} set"), l, m);
                            self.real(&format!("{w} factor"), *f, *g);
                        }
                    }
                    _ => self.errors.push(format!("{w}: {x:?} became {y:?}")),
                }
            }
        }
        self.same(
            "param names",
            a.params.keys().collect::<Vec<_>>(),
            b.params.keys().collect(),
        );
        for (k, v) in &a.params {
            match (v, b.params.get(k)) {
                (Field::Real(x), Some(Field::Real(y))) => self.real(&format!("PARAM {k}"), *x, *y),
                (x, y) => self.same(&format!("PARAM {k}"), Some(x), y),
            }
        }
        self.same("other cards", a.other.len(), b.other.len());
        for (k, (x, y)) in a.other.iter().zip(&b.other).enumerate() {
            self.card(&format!("other card {k} ({})", x.name), x, y);
        }
    }
}

/// Largest change of each kind (translations, rotations) over all subcases and nodes, over
/// the largest original value of that kind.
fn solution_change(a: &BTreeMap<u32, Displacements>, b: &BTreeMap<u32, Displacements>) -> [f64; 2] {
    let (mut d, mut m) = ([0.0f64; 2], [0.0f64; 2]);
    for (id, u) in a {
        let v = b
            .get(id)
            .unwrap_or_else(|| panic!("subcase {id} missing after the round trip"));
        for n in u.nodes() {
            for dof in Dof::ALL {
                let k = usize::from(dof.index() >= 3);
                d[k] = d[k].max((u.get(*n, dof) - v.get(*n, dof)).abs());
                m[k] = m[k].max(u.get(*n, dof).abs());
            }
        }
    }
    [0, 1].map(|k| if m[k] > 0.0 { d[k] / m[k] } else { d[k] })
}

fn has_static_loads(l: &LoadedDeck) -> bool {
    l.deck.case.effective_subcases().iter().all(|(_, r)| r.load.is_some())
}

#[test]
fn every_model_round_trips_in_every_format() {
    let mut failures = Vec::new();
    for case in cases() {
        let original = has_static_loads(&case.loaded).then(|| solve_deck(&case.loaded));
        for (format, tag) in FORMATS {
            let text = written(&case, format);
            let path = std::env::temp_dir().join(format!("wingdiv_roundtrip_{}.{tag}.bdf", case.name));
            let back = reread(&text, &path);
            let mut cmp = Compare {
                format,
                max_rel: 0.0,
                reals: 0,
                errors: Vec::new(),
            };
            cmp.models(&case.loaded.model, &back.model);
            let (ca, cb) = (&case.loaded.deck.case, &back.deck.case);
            // Requests without where they were written (the line numbers change).
            let requests = |c: &CaseControl| {
                let v = c.effective_subcases().into_iter();
                v.map(|(id, r)| {
                    let r = Requests {
                        source: Source::default(),
                        sources: BTreeMap::new(),
                        ..r
                    };
                    format!("{id}: {r:?}")
                })
                .collect::<Vec<_>>()
            };
            cmp.same("subcases", requests(ca), requests(cb));
            cmp.same("sets", &ca.sets, &cb.sets);
            let other = |c: &CaseControl| c.other.iter().map(|(l, _)| l.clone()).collect::<Vec<_>>();
            cmp.same("case control statements", other(ca), other(cb));
            let solution = original.as_ref().map(|u| solution_change(u, &solve_deck(&back)));
            let limit = match format {
                FieldFormat::Free => 0.0,
                FieldFormat::Large => 1e-11,
                FieldFormat::Small => 2e-5,
            };
            println!(
                "{:>45} {tag:>5}: {:>6} reals, max relative change {:.2e}; solution change {}",
                case.name,
                cmp.reals,
                cmp.max_rel,
                solution.map_or("(no static subcase)".into(), |s| format!("{:.2e} / {:.2e}", s[0], s[1])),
            );
            if let Some(s) = solution
                && (s[0] > limit || s[1] > limit)
            {
                cmp.errors
                    .push(format!("static solution changed by {s:?} (limit {limit:e})"));
            }
            for e in cmp.errors.iter().take(20) {
                failures.push(format!("{} ({tag}): {e}", case.name));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} differences:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The decks pyNastran reads in `tools/reference/pynastran_check.py` are what the writer
/// produces today (set `WINGDIV_WRITE_DECKS=1` to rewrite them after a writer change).
#[test]
fn written_decks_are_current() {
    let dir = data_dir().join("pynastran/written");
    let rewrite = std::env::var("WINGDIV_WRITE_DECKS").is_ok_and(|v| v == "1");
    if rewrite {
        std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    }
    let mut stale = Vec::new();
    let mut names = Vec::new();
    for case in cases() {
        for (format, tag) in FORMATS {
            let name = format!("{}.{tag}.bdf", case.name);
            let path = dir.join(&name);
            let text = written(&case, format);
            if rewrite {
                std::fs::write(&path, &text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            } else if std::fs::read_to_string(&path).ok().as_deref() != Some(text.as_str()) {
                stale.push(name.clone());
            }
            names.push(name);
        }
    }
    let mut on_disk: Vec<String> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.file_name().to_string_lossy().into_owned()))
        .filter(|n| n.ends_with(".bdf"))
        .collect();
    on_disk.sort();
    names.sort();
    assert_eq!(
        on_disk, names,
        "tests/data/pynastran/written/ holds other decks than the writer makes"
    );
    assert!(
        stale.is_empty(),
        "these written decks differ from what the writer produces today: {stale:?}; rerun with \
         WINGDIV_WRITE_DECKS=1, then tools/reference/pynastran_check.py"
    );
}
