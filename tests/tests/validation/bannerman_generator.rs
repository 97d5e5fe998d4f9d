//! The built-in thesis wing generator against the reference decks made independently by
//! `tools/reference/make_decks.py` from `shared/BANNERMAN.md`, and so against NASTRAN-95.
//!
//! Checked: the same grids (coordinates to the decks' 8-character precision, 1e-4 in), the
//! same element connectivity and
//! properties (CROD, CSHEAR, skins), and the same 12-subcase flexibility solution as
//! NASTRAN-95's for the aluminum CQUAD2 wing (unswept) and the thesis' composite case 1 at
//! theta = 20 deg, 30 deg sweep (2e-6: CQUAD2 is NASTRAN-95's element, 7 printed digits).
//! The deck constrains R3 explicitly (NASTRAN-95 needs it); the generator leaves it to
//! AUTOSPC, which finds the same DOFs (CQUAD2 has no drilling stiffness).

use std::collections::BTreeMap;
use wingdiv_core::generate::bannerman::{BannermanWing, Skin, SkinElement, layup, upper_load_nodes};
use wingdiv_core::{Displacements, Model, SolveOptions, Structure};
use wingdiv_tests::{data_dir, load_deck, max_relative_difference, reference_static};

fn solve(model: &Model) -> BTreeMap<u32, Displacements> {
    let s = Structure::from_model(
        model,
        &SolveOptions {
            spc_set: Some(1),
            ..Default::default()
        },
    )
    .expect("structure");
    let sets: Vec<u32> = (1..=12).collect();
    sets.iter()
        .copied()
        .zip(s.solve_static(&sets).expect("static"))
        .collect()
}

fn compare(wing: &BannermanWing, deck: &str) {
    let generated = wing.model().expect("generated model");
    let l = load_deck(&data_dir().join(format!("nastran/{deck}.bdf")));
    assert_eq!(generated.nodes.len(), l.model.nodes.len());
    for (id, n) in &generated.nodes {
        let m = &l.model.nodes[id];
        for k in 0..3 {
            assert!(
                (n.x[k] - m.x[k]).abs() < 1e-4,
                "{deck}: grid {} coordinate {k}: {} vs {}",
                id.0,
                n.x[k],
                m.x[k]
            );
        }
    }
    assert_eq!(
        generated.elements.len(),
        l.model.elements.len(),
        "{deck}: element count"
    );
    for (id, c) in &generated.elements {
        let d = &l.model.elements[id];
        assert_eq!(c.name, d.name, "{deck}: element {}", id.0);
        for i in 1..=6 {
            assert_eq!(c.field(i), d.field(i), "{deck}: {} {} field {i}", c.name, id.0);
        }
    }
    assert_eq!(upper_load_nodes().len(), 12);
    let ours = solve(&generated);
    let reference = reference_static(&data_dir().join(format!("nastran/{deck}.nastran95.json")));
    let (et, er) = max_relative_difference(&ours, &reference);
    eprintln!("generator vs {deck} (NASTRAN-95): translations {et:.2e}, rotations {er:.2e}");
    assert!(et < 2e-6 && er < 2e-6, "{deck}: {et:e} {er:e}");
}

#[test]
fn aluminum_cquad2_unswept() {
    compare(
        &BannermanWing {
            skin_element: SkinElement::Cquad2,
            ..Default::default()
        },
        "bannerman_al_quad2",
    );
}

#[test]
fn composite_case1_theta20_sweep30() {
    let wing = BannermanWing {
        sweep_deg: 30.0,
        skin: Skin::Plies(layup(1, 20.0)),
        skin_element: SkinElement::Cquad2,
        mass: false,
    };
    compare(&wing, "bannerman_comp_quad2_case1_th20_sweep30");
}

// Refined wings (issue 9): `WingDimensions { n_spars, span_subdiv, chord_subdiv }`.
//
// Checked: the refined numbering of the thesis layout is the thesis wing (same solution to
// 1e-10 of the largest displacement, measured 5e-12: only the element order, hence the
// summation order of the assembly, differs); a refined
// wing has the expected grids and elements, its rib stations and load points where the
// thesis has them, the cap rods split without changing their total length; no translation
// is left without stiffness (AUTOSPC constrains rotations only: a split shear web without its
// verticals would leave translations free); more than 9 bays build; bad values are named.

mod refined {
    use super::solve;
    use std::collections::BTreeMap;
    use wingdiv_core::generate::bannerman::{BannermanWing, Skin, SkinElement, WingDimensions, layup};
    use wingdiv_core::{Dof, Model, SolveOptions, Structure};

    fn model_of(cards: Vec<wingdiv_core::card::Card>) -> Model {
        let mut m = Model::new();
        for c in cards {
            m.add_card(c).expect("card");
        }
        m
    }

    #[test]
    fn refined_numbering_of_the_thesis_layout_is_the_thesis_wing() {
        for wing in [
            BannermanWing::default(),
            BannermanWing {
                sweep_deg: 30.0,
                skin: Skin::Plies(layup(2, 20.0)),
                skin_element: SkinElement::Cquad2,
                mass: false,
            },
        ] {
            let d = WingDimensions::default();
            let a = solve(&wing.model().expect("thesis"));
            let b = solve(&model_of(wing.refined_cards(&d)));
            let scale = a
                .values()
                .flat_map(|u| u.values.iter())
                .fold(0.0f64, |m, v| m.max(v.abs()));
            for (set, ua) in &a {
                for n in ua.nodes() {
                    for dof in [Dof::Ux, Dof::Uy, Dof::Uz] {
                        let (x, y) = (ua.get(*n, dof), b[set].get(*n, dof));
                        assert!((x - y).abs() <= 1e-10 * scale, "set {set} {n} {dof:?}: {x} vs {y}");
                    }
                }
            }
        }
    }

    #[test]
    fn refined_wing_grids_elements_stations() {
        let d = WingDimensions {
            n_bays: 7,
            n_spars: 3,
            span_subdiv: 3,
            chord_subdiv: 2,
            ..Default::default()
        };
        assert!(!d.is_thesis_layout() && d.problems().is_empty());
        let wing = BannermanWing {
            sweep_deg: 30.0,
            ..Default::default()
        };
        let m = wing.model_with(&d).expect("refined");
        let (nr, nc) = (22usize, 5usize);
        assert_eq!((d.n_rows() as usize, d.n_columns() as usize), (nr, nc));
        assert_eq!(m.nodes.len(), 2 * nr * nc);
        let mut count: BTreeMap<String, usize> = BTreeMap::new();
        for c in m.elements.values() {
            *count.entry(c.name.clone()).or_default() += 1;
        }
        let quads = 2 * (nr - 1) * (nc - 1);
        let spar_webs = 3 * (nr - 1);
        let rib_webs = 7 * (nc - 1);
        // caps 3 spars x 2 x (nr-1); station verticals 3 x 8; web verticals 3 x (nr - 8) and
        // 7 ribs x 2 mid-cell columns; rib caps 7 x 2 x (nc - 1)
        let rods = 3 * 2 * (nr - 1) + 3 * 8 + 3 * (nr - 8) + 7 * 2 + 7 * 2 * (nc - 1);
        assert_eq!(count.get("CQUAD4"), Some(&quads));
        assert_eq!(count.get("CSHEAR"), Some(&(spar_webs + rib_webs)));
        assert_eq!(count.get("CROD"), Some(&rods));
        // Stations, spars and load points where the thesis wing (7 bays) has them.
        let l = 30f64.to_radians();
        let pos = |id: u32| m.nodes[&wingdiv_core::NodeId(id)].x;
        for k in 0..=7u32 {
            let s = 180.0 / 7.0 * k as f64;
            for (w, x_off, z) in [
                (0, 0.0, 2.0),
                (1, 0.0, -2.0),
                (2, 25.0 / l.cos(), 2.0),
                (3, 25.0 / l.cos(), -2.0),
            ] {
                let p = pos(d.station_node(k, w));
                let want = [-s * l.sin() + x_off, s * l.cos(), z];
                for a in 0..3 {
                    assert!((p[a] - want[a]).abs() < 1e-9, "station {k} {w}: {p:?} vs {want:?}");
                }
            }
        }
        assert_eq!(d.load_nodes().len(), 14);
        assert!(d.load_nodes().iter().all(|n| n % 2 == 1), "upper nodes are odd");
        // The spar caps (PROD 4) split without changing their length: 3 spars x 2 x 180 in.
        let len: f64 = m
            .elements
            .values()
            .filter(|c| c.name == "CROD" && c.field(2) == &wingdiv_core::card::Field::Int(4))
            .map(|c| {
                let (a, b) = (c.field(3), c.field(4));
                let id = |f: &wingdiv_core::card::Field| match f {
                    wingdiv_core::card::Field::Int(v) => *v as u32,
                    _ => 0,
                };
                let (p, q) = (pos(id(a)), pos(id(b)));
                ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
            })
            .sum();
        assert!((len - 6.0 * 180.0).abs() < 1e-9, "spar cap length {len}");
        // Only rotations are constrained automatically: every translation has stiffness.
        let s = Structure::from_model(
            &m,
            &SolveOptions {
                spc_set: Some(1),
                ..Default::default()
            },
        )
        .expect("refined structure");
        assert!(
            s.autospc.iter().all(|d| matches!(d.dof, Dof::Rx | Dof::Ry | Dof::Rz)),
            "translations constrained automatically: {:?}",
            s.autospc
                .iter()
                .filter(|d| !matches!(d.dof, Dof::Rx | Dof::Ry | Dof::Rz))
                .take(5)
                .collect::<Vec<_>>()
        );
        let u = s.solve_static(&[14]).expect("tip load");
        assert!(u[0].get(wingdiv_core::NodeId(d.load_nodes()[13]), Dof::Uz) > 0.0);
    }

    #[test]
    fn more_than_nine_bays_and_bad_values() {
        let d = WingDimensions {
            n_bays: 12,
            ..Default::default()
        };
        assert!(d.problems().is_empty());
        let m = BannermanWing::default().model_with(&d).expect("12 bays");
        assert_eq!(m.nodes.len(), 52);
        assert_eq!(solve(&m).len(), 12);
        let bad = WingDimensions {
            n_bays: 0,
            n_spars: 1,
            span_subdiv: 0,
            chord_subdiv: 0,
            ..Default::default()
        };
        let p = bad.problems().join("\n");
        for name in ["n_bays", "n_spars", "span_subdiv", "chord_subdiv"] {
            assert!(p.contains(name), "{name}: {p}");
        }
        let huge = WingDimensions {
            span_subdiv: 100_000,
            chord_subdiv: 100_000,
            ..Default::default()
        };
        assert!(huge.problems().join("").contains("grids"));
        let e = BannermanWing::default()
            .model_with(&bad)
            .expect_err("bad dimensions")
            .to_string();
        assert!(e.contains("n_spars"), "{e}");
    }
}

// Parallel element assembly (issue 9): element matrices computed on rayon's pool and scattered
// in element order give the serial matrix to the bit (stiffness and mass, a refined composite
// wing with 10 stacked plies: 2,000 elements over several assembly chunks).
#[test]
fn parallel_assembly_is_bit_identical() {
    use wingdiv_core::assembly::{Assembler, MatrixKind};
    use wingdiv_core::dofmap::DofMap;
    use wingdiv_core::generate::bannerman::WingDimensions;
    let d = WingDimensions {
        span_subdiv: 8,
        chord_subdiv: 5,
        ..Default::default()
    };
    let m = BannermanWing {
        sweep_deg: 30.0,
        skin: Skin::Plies(layup(1, 20.0)),
        skin_element: SkinElement::Cquad4,
        mass: true,
    }
    .model_with(&d)
    .expect("refined composite");
    let geometry = m.geometry().expect("geometry");
    let elements = m.build_elements(&geometry).expect("elements");
    assert!(
        elements.len() > 4096,
        "{} elements: more than one chunk",
        elements.len()
    );
    let map = DofMap::new(&m, Some(1), None, &[]).expect("map");
    let asm = Assembler::new(&map, &elements, &geometry);
    for kind in [MatrixKind::Stiffness, MatrixKind::Mass(wingdiv_core::MassKind::Lumped)] {
        let (a, _) = asm.assemble_with(&map, &elements, kind, true);
        let (b, _) = asm.assemble_with(&map, &elements, kind, false);
        assert!(
            a.values.iter().zip(&b.values).all(|(x, y)| x.to_bits() == y.to_bits()),
            "{kind:?}"
        );
    }
}

// Refined decks against NASTRAN-95 and MYSTRAN (issue 9). Decks written by
// `wingdiv bench --export-bdf tests/data/refined/<deck>.bdf --level 2 ...` (R3 constrained
// explicitly for NASTRAN-95), solved by `tools/reference/run_references.py`; the JSON is
// committed beside the decks in `tests/data/refined/`. 12 subcases: unit +z at the load points.
// - `refined_al_quad2_3spar_l2_sweep30`: 3 spars, 2 x 2 elements per cell, CQUAD2, 30 deg:
//   NASTRAN-95 to 2e-6 (the same element; 7 printed digits), as the thesis decks.
// - `refined_al_quad4_l2_sweep30`: 2 x 2 per bay, CQUAD4, 30 deg: both references to 5e-3 in
//   translations, measured 3.7e-3 against NASTRAN-95 and MYSTRAN with the default drilling
//   spring (3.0e-3 before it, with the Hughes-Brezzi term, which the decks' R3 constraint made
//   lock part of the skins' in-plane bending, as the references' bilinear membrane does; the
//   thesis deck at the same sweep measures 1.1e-2, from the references' bilinear membrane
//   against wingdiv's QM6 on parallelogram skins; the refined mesh narrows that gap as it
//   should); rotations within 2x
//   the two references' spread of each other (1.4e-2 here; measured 2.2e-2 against NASTRAN-95:
//   local rotations under point loads come from each code's own plate-bending quad).
// Also: each deck read back is the generator's model with R3 constrained (a solve of both
// agrees to 1e-5 of the largest displacement: the decks' 8-character fields round the
// coordinates).
mod refined_reference {
    use wingdiv_core::generate::bannerman::{BannermanWing, SkinElement, WingDimensions};
    use wingdiv_tests::{data_dir, load_deck, max_relative_difference, reference_static, solve_deck};

    fn check(name: &str, solver: &str, tol_t: f64, tol_r: f64) -> (f64, f64) {
        let dir = data_dir().join("refined");
        let l = load_deck(&dir.join(format!("{name}.bdf")));
        let ours = solve_deck(&l);
        let reference = reference_static(&dir.join(format!("{name}.{solver}.json")));
        assert_eq!(reference.len(), 12, "{name}: 12 subcases");
        let (et, er) = max_relative_difference(&ours, &reference);
        eprintln!("{name} vs {solver}: translations {et:.3e}, rotations {er:.3e}");
        assert!(et <= tol_t, "{name} vs {solver}: translations {et:.3e} > {tol_t:e}");
        assert!(er <= tol_r, "{name} vs {solver}: rotations {er:.3e} > {tol_r:e}");
        (et, er)
    }

    fn deck_is_generator(name: &str, wing: &BannermanWing, d: &WingDimensions) {
        let l = load_deck(&data_dir().join("refined").join(format!("{name}.bdf")));
        let from_deck = solve_deck(&l);
        // The generated model with the deck's explicit R3 constraint. The decks predate the
        // generator's `PARAM,WDDRILL,HB` for CQUAD4 skins and were solved as written, so they use
        // the default drilling spring: the comparison drops the PARAM (with R3 constrained the
        // Hughes-Brezzi term would lock the skins' in-plane bending, 5e-3 here).
        let mut m = wing.model_with(d).expect("generated");
        m.params.remove("WDDRILL");
        let last = m.nodes.keys().next_back().map_or(1, |n| n.0) as i64;
        use wingdiv_core::card::{Card, Field};
        let f = vec![
            Field::Int(1),
            Field::Int(6),
            Field::Int(1),
            Field::Str("THRU".into()),
            Field::Int(last),
        ];
        m.add_card(Card::new("SPC1", f, wingdiv_core::Source::generated("test")))
            .expect("SPC1");
        let generated = super::solve(&m);
        let scale = generated
            .values()
            .flat_map(|u| u.values.iter())
            .fold(0.0f64, |m, v| m.max(v.abs()));
        for (set, u) in &generated {
            let v = &from_deck[set];
            for n in u.nodes() {
                for k in 0..3 {
                    let (a, b) = (u.translation(*n)[k], v.translation(*n)[k]);
                    assert!((a - b).abs() <= 1e-5 * scale, "{name} set {set} {n}: {a} vs {b}");
                }
            }
        }
    }

    #[test]
    fn refined_quad2_three_spars_vs_nastran95() {
        let d = WingDimensions {
            n_spars: 3,
            span_subdiv: 2,
            chord_subdiv: 2,
            ..Default::default()
        };
        let wing = BannermanWing {
            sweep_deg: 30.0,
            skin_element: SkinElement::Cquad2,
            ..Default::default()
        };
        deck_is_generator("refined_al_quad2_3spar_l2_sweep30", &wing, &d);
        check("refined_al_quad2_3spar_l2_sweep30", "nastran95", 2e-6, 2e-6);
    }

    #[test]
    fn refined_quad4_vs_nastran95_and_mystran() {
        let d = WingDimensions {
            span_subdiv: 2,
            chord_subdiv: 2,
            ..Default::default()
        };
        let wing = BannermanWing {
            sweep_deg: 30.0,
            ..Default::default()
        };
        deck_is_generator("refined_al_quad4_l2_sweep30", &wing, &d);
        let name = "refined_al_quad4_l2_sweep30";
        let dir = data_dir().join("refined");
        let n95 = reference_static(&dir.join(format!("{name}.nastran95.json")));
        let mys = reference_static(&dir.join(format!("{name}.mystran.json")));
        // The references' spread of each other in rotations (over the largest rotation).
        let (mut d, mut m) = (0.0f64, 0.0f64);
        for (id, grids) in &n95 {
            for (g, (_, r)) in grids {
                let r2 = mys[id][g].1;
                for k in 0..3 {
                    d = d.max((r[k] - r2[k]).abs());
                    m = m.max(r[k].abs());
                }
            }
        }
        let spread_r = d / m;
        eprintln!("{name}: NASTRAN-95 vs MYSTRAN rotations {spread_r:.3e}");
        check(name, "nastran95", 5e-3, 2.0 * spread_r.max(1e-3));
        check(name, "mystran", 5e-3, 2.0 * spread_r.max(1e-3));
    }
}

/// The generator's mass model (the thesis gives no mass; issue 16) against its closed form:
/// the weight of every member of the unswept thesis wing summed by hand, over g.
///
/// Members (BANNERMAN.md, 6 bays of 30 in, box 25 x 4 in): two skins of 180 x 25 in²
/// (aluminum 0.0525 in thick, or 10 plies of 0.00525 in), spar webs 2 x 180 x 4 in² x
/// 0.06 in, rib webs 6 x 25 x 4 in² x 0.04 in, spar caps 4 x 180 in x 0.25 in², rib caps
/// 12 x 25 in (stations 1..6, upper and lower) and verticals 14 x 4 in (stations 0..6, front
/// and rear spar) x 0.0625 in², plus the non-structural mass on both skins.
/// Densities: aluminum 0.100, plies 0.057 lb/in³. Tolerance 1e-12 relative: the same products
/// summed in another order (the lumped mass puts each element's share on its grids; the
/// rigid-body mass sums them back); a missing member, a ply density on the aluminum or the
/// NSM on one skin only is off by > 1e-3.
#[test]
fn mass_model_is_the_members_weight_over_g() {
    use wingdiv_core::MassKind;
    use wingdiv_core::generate::bannerman::{G_IN_S2, WingDimensions};
    let nsm = 0.002; // lb/in² on each skin
    let (skin_area, t) = (2.0 * 180.0 * 25.0, 0.0525);
    let frame_weight = 0.1
        * (2.0 * 180.0 * 4.0 * 0.06
            + 6.0 * 25.0 * 4.0 * 0.04
            + 4.0 * 180.0 * 0.25
            + (12.0 * 25.0 + 14.0 * 4.0) * 0.0625);
    let dims = WingDimensions {
        nsm_skin_lb_in2: nsm,
        ..Default::default()
    };
    for (skin, skin_density) in [(Skin::Aluminum, 0.1), (Skin::Plies(layup(1, 20.0)), 0.057)] {
        for element in [SkinElement::Cquad2, SkinElement::Cquad4] {
            let weight = |mass: bool, dims: &WingDimensions| {
                let model = BannermanWing {
                    sweep_deg: 0.0,
                    skin: skin.clone(),
                    skin_element: element,
                    mass,
                }
                .model_with(dims)
                .expect("model");
                let options = SolveOptions {
                    spc_set: Some(1),
                    ..Default::default()
                };
                let s = Structure::new(&model.build().expect("build"), &options).expect("structure");
                s.mass_and_cg(MassKind::Lumped).0[2] * G_IN_S2
            };
            let expected = frame_weight + skin_area * (t * skin_density + nsm);
            let got = weight(true, &dims);
            assert!(
                (got - expected).abs() <= 1e-12 * expected,
                "{skin:?} {element:?}: {got} lb, closed form {expected} lb"
            );
            assert_eq!(
                weight(false, &dims),
                0.0,
                "{skin:?} {element:?}: mass = false is massless"
            );
        }
    }
}

/// A skin by bay (`Skin::Bays`): with every bay's plies equal it is the uniform skin card for
/// card (both layouts); a bay's angles reach only that bay's elements; a list per bay is
/// required, each as long.
#[test]
fn skin_by_bay_is_the_uniform_skin_when_the_bays_agree() {
    use wingdiv_core::generate::bannerman::WingDimensions;
    for dims in [
        WingDimensions::default(),
        WingDimensions {
            span_subdiv: 2,
            chord_subdiv: 2,
            ..Default::default()
        },
    ] {
        let wing = |skin: Skin| BannermanWing {
            sweep_deg: 30.0,
            skin,
            ..Default::default()
        };
        let uniform = wing(Skin::Plies(layup(2, 20.0))).cards_with(&dims);
        let bays = wing(Skin::Bays(vec![layup(2, 20.0); 6])).cards_with(&dims);
        assert_eq!(uniform, bays);
        let mut tip = vec![layup(2, 20.0); 6];
        tip[5][0] = 35.0;
        let moved = wing(Skin::Bays(tip)).cards_with(&dims);
        let changed = uniform.iter().zip(&moved).filter(|(a, b)| a != b).count();
        // ply 1 of the tip bay, upper and lower skins: 2 elements per bay on the thesis
        // layout, 2 x (span_subdiv x chord_subdiv) refined
        let per_bay = 2 * (dims.span_subdiv * dims.chord_subdiv) as usize;
        assert_eq!(changed, per_bay, "{:?}", dims.span_subdiv);
        let e = wing(Skin::Bays(vec![layup(2, 20.0); 5]))
            .model_with(&dims)
            .expect_err("refused")
            .to_string();
        assert!(e.contains("5 ply lists for 6 bays"), "{e}");
        let mut ragged = vec![layup(2, 20.0); 6];
        ragged[2].pop();
        let e = wing(Skin::Bays(ragged))
            .model_with(&dims)
            .expect_err("refused")
            .to_string();
        assert!(e.contains("differ in length"), "{e}");
    }
}
