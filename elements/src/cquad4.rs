//! CQUAD4: four-node flat shell (membrane, bending, transverse shear, drilling).
//!
//! Card: `EID PID G1 G2 G3 G4 THETA/MCID ZOFFS | blank TFLAG T1 T2 T3 T4`.
//!
//! Formulation ([`crate::shell`]): QM6 incompatible-mode membrane (Taylor-corrected, passes
//! the patch test, does not lock in in-plane bending of rectangles), MITC4 bending and
//! transverse shear, full A-B-D coupling, mean-plane projection with rigid links for warped
//! elements.
//!
//! * Drilling (the rotation about the normal), with Nastran's semantics by default: a
//!   `PARAM,K6ROT` spring on each node's normal rotation, `K6ROT * 1e-6 * A33 * area`
//!   (K6ROT default 100.0, MSC's), uncoupled from the membrane, so GRID PS=6, an SPC on 6 or
//!   AUTOSPC leave every in-plane answer unchanged; `K6ROT 0.0` adds none (AUTOSPC then
//!   removes the singular rotations). `PARAM,WDDRILL,HB` (a wingdiv parameter) selects the
//!   Hughes-Brezzi drilling term instead, coupled to the membrane's rotation: use it for
//!   twisted, folded or faceted shells (MacNeal-Harder twisted beam: 2.35 of the reference
//!   with the default, 0.999 with HB), never with R3 constrained (it then locks in-plane
//!   bending). See [`crate::shell::stiffness_input::Drilling`].
//! * Element axes: MSC convention, `x` bisects the angle between the diagonals G1->G3 and
//!   -(G2->G4) (parallel to G1->G2 for a rectangle). THETA is measured from the G1->G2
//!   edge, as in MSC Nastran, NASTRAN-95 and MYSTRAN (checked against both on the thesis
//!   wing's 30 deg parallelogram skins); an integer MCID uses the projection of that
//!   system's x axis on the element plane.
//! * ZOFFS: supported (the section is moved by ZOFFS along the normal, giving membrane-bending
//!   coupling).
//! * T1..T4 and TFLAG (0: absolute; 1: fractions of the PSHELL T; a blank corner is T): the
//!   thickness varies bilinearly over the element, and the membrane (`t`), MID4 coupling
//!   (`t^2`), bending (`t^3`), transverse shear (`t`) and mass follow it at each Gauss point.
//!   A corner of 0.0 is a zero thickness (MSC; NASTRAN-95 reads it as blank), with a warning;
//!   all zero, or negative, is an error. With a PCOMP, corner thicknesses must equal the
//!   laminate's.
//! * PSHELL without MID3: Kirchhoff limit through a stiff shear penalty
//!   ([`crate::shell::stiffness_input::KIRCHHOFF_SHEAR_FACTOR`]); see
//!   [`crate::section`] for every PSHELL field.
//! * Mass, translational only (no rotary inertia): lumped, `mu area / 4` per node for a
//!   uniform element (`mu = rho t + NSM`); coupled (`PARAM,COUPMASS` > 0) `int mu N_i N_j dA`.
//!   Tapered elements: see [`crate::shell::element`].

use crate::shell::element::{ShellLayout, build_flat_shell};
use wingdiv_core::{BuildContext, Card, Element, ModelError};

/// Field positions of CQUAD4.
pub const LAYOUT: ShellLayout = ShellLayout {
    card: "CQUAD4",
    nodes: 4,
    theta: 7,
    zoffs: 8,
    tflag: 10,
};

fn build_cquad4(card: &Card, ctx: &BuildContext<'_>) -> Result<Box<dyn Element>, ModelError> {
    Ok(Box::new(build_flat_shell(card, ctx, LAYOUT)?))
}

wingdiv_core::register_element! {
    wingdiv_core::ElementType {
        card: "CQUAD4",
        properties: &["PSHELL", "PCOMP"],
        summary: "4-node flat shell: QM6 membrane, MITC4 bending/shear, drilling, warping links",
        build: build_cquad4,
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use crate::testing::{
        assert_rigid_body_free, assert_rotation_invariant, assert_symmetric, build, null_space_dim, rotate_points,
        stiffness,
    };
    use nalgebra::{DMatrix, Rotation3, Vector3};
    use wingdiv_core::error::ErrorClass;
    use wingdiv_core::{Card, Field, MassKind, Model, ModelError, card};

    fn quad_model_with(p: &[Vector3<f64>; 4], quad: Card, mid3: bool, params: &[(&str, Field)]) -> Model {
        let mut m = Model::new();
        for (i, x) in p.iter().enumerate() {
            m.add_grid(i as u32 + 1, [x.x, x.y, x.z]).unwrap();
        }
        m.add_card(card!("MAT1", [1, 1.0e7, Field::Blank, 0.3, 2.5])).unwrap();
        let mid3 = if mid3 { Field::Int(1) } else { Field::Blank };
        m.add_card(card!("PSHELL", [5, 1, 0.1, 1, Field::Blank, mid3, Field::Blank, 0.05]))
            .unwrap();
        for (name, v) in params {
            m.add_card(card!("PARAM", [*name, v.clone()])).unwrap();
        }
        m.add_card(quad).unwrap();
        m
    }

    fn quad_model(p: &[Vector3<f64>; 4], quad: Card, mid3: bool) -> Model {
        quad_model_with(p, quad, mid3, &[])
    }

    fn quad_stiffness_with(
        p: &[Vector3<f64>; 4],
        theta: f64,
        zoffs: f64,
        mid3: bool,
        params: &[(&str, Field)],
    ) -> DMatrix<f64> {
        let m = quad_model_with(p, card!("CQUAD4", [7, 5, 1, 2, 3, 4, theta, zoffs]), mid3, params);
        stiffness(build(&m)[0].as_ref())
    }

    fn quad_stiffness(p: &[Vector3<f64>; 4], theta: f64, zoffs: f64, mid3: bool) -> DMatrix<f64> {
        quad_stiffness_with(p, theta, zoffs, mid3, &[])
    }

    fn build_error(p: &[Vector3<f64>; 4], quad: Card) -> ModelError {
        let m = quad_model(p, quad, true);
        let g = m.geometry().unwrap();
        match m.build_elements(&g) {
            Ok(_) => panic!("expected a build error"),
            Err(e) => e,
        }
    }

    fn flat() -> [Vector3<f64>; 4] {
        [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(2.0, 0.1, 0.0),
            Vector3::new(2.3, 1.2, 0.0),
            Vector3::new(-0.2, 0.9, 0.0),
        ]
    }

    fn warped() -> [Vector3<f64>; 4] {
        [
            Vector3::new(0.0, 0.0, 0.1),
            Vector3::new(2.0, 0.1, -0.05),
            Vector3::new(2.3, 1.2, 0.12),
            Vector3::new(-0.2, 0.9, -0.08),
        ]
    }

    fn corner_card(tflag: Field, t: [Field; 4]) -> Card {
        let [t1, t2, t3, t4] = t;
        card!(
            "CQUAD4",
            [
                7,
                5,
                1,
                2,
                3,
                4,
                Field::Blank,
                Field::Blank,
                Field::Blank,
                tflag,
                t1,
                t2,
                t3,
                t4
            ]
        )
    }

    /// Symmetric, exactly six zero eigenvalues, for flat and warped quads, with and without
    /// MID3 and with an offset, under both drilling options. With the Hughes-Brezzi term
    /// (PARAM WDDRILL HB) and with K6ROT = 0 the six rigid-body motions are free; with the
    /// default K6ROT = 100 the element differs from K6ROT = 0 by exactly a spring
    /// `100e-6 G t area` about the element normal at each node (tolerances: round-off only).
    #[test]
    fn free_quad_has_six_rigid_modes() {
        let hb = [("WDDRILL", Field::from("HB"))];
        let none = [("K6ROT", Field::Real(0.0))];
        for p in [flat(), warped()] {
            for (zoffs, mid3) in [(0.0, true), (0.04, true), (0.0, false)] {
                for params in [&hb[..], &[]] {
                    let k = quad_stiffness_with(&p, 25.0, zoffs, mid3, params);
                    assert_symmetric(&k, 1e-12);
                    assert_eq!(null_space_dim(&k, 1e-9), 6, "zoffs {zoffs} mid3 {mid3} {params:?}");
                }
                assert_rigid_body_free(&quad_stiffness_with(&p, 25.0, zoffs, mid3, &hb), &p, 1e-9);
                let k0 = quad_stiffness_with(&p, 25.0, zoffs, mid3, &none);
                assert_rigid_body_free(&k0, &p, 1e-9);
                let k = quad_stiffness(&p, 25.0, zoffs, mid3);
                let (d13, d24) = (p[2] - p[0], p[3] - p[1]);
                let normal = d13.cross(&d24).normalize();
                let area = 0.5 * d13.cross(&d24).norm();
                let spring = 100.0 * 1e-6 * (1.0e7 / 2.6) * 0.1 * area;
                let mut expected = DMatrix::zeros(24, 24);
                for i in 0..4 {
                    let nn = normal * normal.transpose() * spring;
                    expected.view_mut((6 * i + 3, 6 * i + 3), (3, 3)).copy_from(&nn);
                }
                let diff = (&k - &k0 - &expected).amax();
                assert!(diff <= 1e-9 * k.amax(), "spring mismatch {diff:e}");
            }
        }
    }

    /// The stiffness rotates with the element, flat or warped (1e-9 relative).
    #[test]
    fn quad_rotation_invariant() {
        let r = Rotation3::from_euler_angles(0.7, 0.4, -2.2);
        for p in [flat(), warped()] {
            let rp = rotate_points(&p, &r);
            for params in [&[("WDDRILL", Field::from("HB"))][..], &[]] {
                let k = quad_stiffness_with(&p, 15.0, 0.02, true, params);
                let kr = quad_stiffness_with(&[rp[0], rp[1], rp[2], rp[3]], 15.0, 0.02, true, params);
                assert_rotation_invariant(&k, &kr, r.matrix(), 1e-9);
            }
        }
    }

    /// Wrong inputs are rejected with a message naming the problem.
    #[test]
    fn rejects_bad_cards() {
        let mut bow = flat();
        bow[2] = Vector3::new(0.5, 0.3, 0.0);
        let e = build_error(&bow, card!("CQUAD4", [7, 5, 1, 2, 3, 4]));
        assert!(e.to_string().contains("convex"), "{e}");
        let b = Field::Blank;
        let e = build_error(
            &flat(),
            corner_card(b.clone(), [b.clone(), (-0.1).into(), b.clone(), b.clone()]),
        );
        assert!(e.to_string().contains("T2") && e.to_string().contains(">= 0.0"), "{e}");
        let e = build_error(
            &flat(),
            corner_card(2.into(), [b.clone(), b.clone(), b.clone(), b.clone()]),
        );
        assert!(e.to_string().contains("TFLAG"), "{e}");
        let z = Field::Real(0.0);
        let e = build_error(
            &flat(),
            corner_card(b.clone(), [z.clone(), z.clone(), z.clone(), z.clone()]),
        );
        assert!(e.to_string().contains("every corner thickness"), "{e}");
        let m = quad_model_with(
            &flat(),
            card!("CQUAD4", [7, 5, 1, 2, 3, 4]),
            true,
            &[("WDDRILL", "XX".into())],
        );
        let g = m.geometry().unwrap();
        let e = m.build_elements(&g).unwrap_err();
        assert!(e.to_string().contains("PARAM WDDRILL"), "{e}");
        let m = quad_model_with(
            &flat(),
            card!("CQUAD4", [7, 5, 1, 2, 3, 4]),
            true,
            &[("K6ROT", (-1.0).into())],
        );
        let e = m.build_elements(&g).unwrap_err();
        assert!(e.to_string().contains("PARAM K6ROT"), "{e}");
    }

    /// A MAT1 whose NU, implied by E and G (NU blank), is outside (-1, 0.5) is refused with a
    /// `material` error naming the element, its PSHELL and the MAT1 (here E = 1e7, G = 2e6:
    /// NU = 1.5); with NU = 0.3 the same element builds.
    #[test]
    fn refuses_implied_nu_out_of_range() {
        let mut m = quad_model(&flat(), card!("CQUAD4", [7, 5, 1, 2, 3, 4]), true);
        m.materials.clear();
        m.add_card(card!("MAT1", [1, 1.0e7, 2.0e6])).unwrap();
        let g = m.geometry().unwrap();
        let e = match m.build_elements(&g) {
            Ok(_) => panic!("a plate with NU = 1.5 must be refused"),
            Err(e) => e,
        };
        let text = e.to_string();
        assert_eq!(e.class(), ErrorClass::Material, "{text}");
        for part in ["CQUAD4 7", "PSHELL 5", "MAT1 1", "NU = 1.5", "(-1, 0.5)"] {
            assert!(text.contains(part), "'{part}' missing: {text}");
        }
    }

    /// Corner thicknesses: all corners at 0.2 on a T = 0.1 PSHELL is the uniform T = 0.2
    /// element (membrane x2, bending x8), whether given absolute (TFLAG 0) or relative
    /// (TFLAG 1, 2.0), and the same as blank corners when equal to T (1e-12 relative).
    #[test]
    fn corner_thicknesses_scale_the_section() {
        let b = Field::Blank;
        let two = Field::Real(0.2);
        let abs = quad_model(
            &flat(),
            corner_card(b.clone(), [two.clone(), two.clone(), two.clone(), two]),
            true,
        );
        let rel = quad_model(
            &flat(),
            corner_card(1.into(), [2.0.into(), 2.0.into(), 2.0.into(), 2.0.into()]),
            true,
        );
        let same = quad_model(
            &flat(),
            corner_card(b.clone(), [0.1.into(), b.clone(), 0.1.into(), b]),
            true,
        );
        let mut thick = quad_model(&flat(), card!("CQUAD4", [7, 5, 1, 2, 3, 4]), true);
        thick.properties.clear();
        thick
            .add_card(card!("PSHELL", [5, 1, 0.2, 1, Field::Blank, 1, Field::Blank, 0.05]))
            .unwrap();
        let plain = stiffness(build(&quad_model(&flat(), card!("CQUAD4", [7, 5, 1, 2, 3, 4]), true))[0].as_ref());
        let k_thick = stiffness(build(&thick)[0].as_ref());
        for (m, reference) in [(&abs, &k_thick), (&rel, &k_thick), (&same, &plain)] {
            let k = stiffness(build(m)[0].as_ref());
            assert!((&k - reference).amax() <= 1e-12 * reference.amax());
        }
    }

    /// A linear taper: the mass is `int (rho t + NSM) dA`, lumped and consistent alike (each
    /// translation carries the total), and the lumped masses are the row sums
    /// `int N_i (rho t + NSM) dA` of a rectangle, which follow the thickness (1e-12 relative).
    #[test]
    fn tapered_mass() {
        let rect = [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(2.0, 0.0, 0.0),
            Vector3::new(2.0, 1.0, 0.0),
            Vector3::new(0.0, 1.0, 0.0),
        ];
        let m = quad_model(
            &rect,
            corner_card(Field::Blank, [0.2.into(), 0.1.into(), 0.1.into(), 0.2.into()]),
            true,
        );
        let e = &build(&m)[0];
        let total = (2.5 * 0.15 + 0.05) * 2.0;
        for kind in [MassKind::Lumped, MassKind::Consistent] {
            let mut mm = DMatrix::zeros(24, 24);
            assert!(e.mass(kind, &mut mm));
            let ux: f64 = (0..4)
                .flat_map(|a| (0..4).map(move |b| (a, b)))
                .map(|(a, b)| mm[(6 * a, 6 * b)])
                .sum();
            assert!((ux - total).abs() <= 1e-12 * total, "{kind:?}: {ux} vs {total}");
            assert!(mm[(3, 3)] == 0.0 && mm[(5, 5)] == 0.0);
        }
        let mut mm = DMatrix::zeros(24, 24);
        e.mass(MassKind::Lumped, &mut mm);
        // Row sums of int N_i (rho t + nsm) dA on a rectangle: (2 t_i + t_j)/12 area rho + nsm area/4.
        let expect = |ti: f64, tj: f64| 2.5 * (2.0 * ti + tj) / 12.0 * 2.0 + 0.05 * 2.0 / 4.0;
        assert!((mm[(0, 0)] - expect(0.2, 0.1)).abs() <= 1e-12 && (mm[(6, 6)] - expect(0.1, 0.2)).abs() <= 1e-12);
    }

    /// An integer MCID whose x axis is turned 30 degrees about z gives the same stiffness as
    /// THETA = 30.0 on a rectangle (element x = G1->G2), for an anisotropic MAT2 (1e-12).
    #[test]
    fn mcid_equals_theta() {
        let rect = [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(2.0, 0.0, 0.0),
            Vector3::new(2.0, 1.0, 0.0),
            Vector3::new(0.0, 1.0, 0.0),
        ];
        let k = |theta: Field| {
            let mut m = Model::new();
            for (i, x) in rect.iter().enumerate() {
                m.add_grid(i as u32 + 1, [x.x, x.y, x.z]).unwrap();
            }
            m.add_card(card!("MAT2", [1, 3.0e7, 0.4e7, 0.0, 1.0e7, 0.0, 0.6e7]))
                .unwrap();
            m.add_card(card!("PSHELL", [5, 1, 0.1])).unwrap();
            let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
            m.add_card(card!("CORD2R", [3, 0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, c, s, 0.0]))
                .unwrap();
            m.add_card(card!("CQUAD4", [7, 5, 1, 2, 3, 4, theta])).unwrap();
            stiffness(build(&m)[0].as_ref())
        };
        let (by_theta, by_mcid, plain) = (k(Field::Real(30.0)), k(Field::Int(3)), k(Field::Blank));
        assert!((&by_theta - &by_mcid).amax() <= 1e-12 * by_theta.amax());
        assert!((&by_theta - &plain).amax() > 1e-3 * by_theta.amax());
    }

    /// Uniform thickness: lumped mass rho t A / 4 + NSM A / 4 per node on the translations,
    /// none on rotations; consistent: `int mu N_i N_j dA`, whose entries sum to the total
    /// (exact to round-off).
    #[test]
    fn lumped_mass_splits_total() {
        let m = quad_model(&flat(), card!("CQUAD4", [7, 5, 1, 2, 3, 4]), true);
        let e = &build(&m)[0];
        let p = flat();
        let area = 0.5 * ((p[2] - p[0]).cross(&(p[3] - p[1]))).norm();
        let total = (2.5 * 0.1 + 0.05) * area;
        let mut mm = DMatrix::zeros(24, 24);
        assert!(e.mass(MassKind::Lumped, &mut mm));
        assert!((mm.trace() - 3.0 * total).abs() <= 1e-12 * total);
        assert!((mm[(0, 0)] - total / 4.0).abs() <= 1e-12 * total && mm[(3, 3)] == 0.0);
        let mut mc = DMatrix::zeros(24, 24);
        assert!(e.mass(MassKind::Consistent, &mut mc));
        assert!((mc.sum() - 3.0 * total).abs() <= 1e-12 * total);
        assert!(mc[(0, 6)] > 0.0 && mc[(0, 1)] == 0.0 && mc[(3, 3)] == 0.0);
    }

    /// The material derivative through the QM6 condensation: a three-ply laminate (MAT8, plies
    /// at 0, 45 and -30 deg to the element's THETA) on the warped quad with an offset, with
    /// the default K6ROT springs and with the Hughes-Brezzi drilling term, and one MAT2 ply
    /// under a PSHELL without MID3 (the Kirchhoff shear penalty, whose derivative is that of
    /// the largest eigenvalue of D). `dK/dTHETA` from
    /// five builds (the section's exact DFT) and the condensation's derivative against a
    /// Richardson central difference of the built stiffness (steps 1e-3 and 2e-3 rad:
    /// truncation ~1e-12; tolerance 1e-8 of the largest entry, the differences' round-off).
    #[test]
    fn material_derivative_through_the_condensation() {
        let hb = || vec![("WDDRILL", Field::Str("HB".into()))];
        for (pcomp, params) in [(true, vec![]), (true, hb()), (false, vec![])] {
            let model = |theta_deg: f64| {
                let p = warped();
                let mut m = Model::new();
                for (i, x) in p.iter().enumerate() {
                    m.add_grid(i as u32 + 1, [x.x, x.y, x.z]).unwrap();
                }
                m.add_card(card!("MAT8", [2, 2.1e7, 1.4e6, 0.3, 7.0e5, 5.0e5, 4.0e5, 0.057]))
                    .unwrap();
                if !pcomp {
                    // one orthotropic ply as the generator writes it: MAT2, PSHELL without MID3
                    // (the Kirchhoff shear penalty, from the largest eigenvalue of D)
                    m.add_card(card!("MAT2", [6, 2.1e7, 4.2e5, 0.0, 1.4e6, 0.0, 7.0e5, 0.057]))
                        .unwrap();
                    m.add_card(card!("PSHELL", [6, 6, 0.005, 6, 1.0])).unwrap();
                }
                if pcomp {
                    m.add_card(card!(
                        "PCOMP",
                        [
                            6,
                            Field::Blank,
                            Field::Blank,
                            Field::Blank,
                            Field::Blank,
                            Field::Blank,
                            Field::Blank,
                            Field::Blank,
                            2,
                            0.005,
                            0.0,
                            Field::Blank,
                            2,
                            0.005,
                            45.0,
                            Field::Blank,
                            2,
                            0.005,
                            -30.0,
                            Field::Blank
                        ]
                    ))
                    .unwrap();
                }
                for (name, v) in &params {
                    m.add_card(card!("PARAM", [*name, v.clone()])).unwrap();
                }
                m.add_card(card!("CQUAD4", [7, 6, 1, 2, 3, 4, theta_deg, 0.01]))
                    .unwrap();
                m
            };
            let theta = 20.0;
            let builds: Vec<_> = (0..5)
                .map(|j| build(&model(theta + 36.0 * f64::from(j))).remove(0))
                .collect();
            let weights = wingdiv_core::element::angle_derivative_weights();
            let others: Vec<(f64, &dyn wingdiv_core::Element)> =
                weights.iter().zip(&builds).map(|(w, e)| (*w, e.as_ref())).collect();
            let mut dk = DMatrix::zeros(24, 24);
            assert!(
                builds[0].material_derivative(&others, &mut dk),
                "a CQUAD4 has a material derivative"
            );
            let k_at = |rad: f64| stiffness(build(&model(theta + rad.to_degrees())).remove(0).as_ref());
            let cd = |h: f64| (k_at(h) - k_at(-h)) / (2.0 * h);
            let fd = (cd(1e-3) * 4.0 - cd(2e-3)) / 3.0;
            let err = (&dk - &fd).amax() / fd.amax();
            eprintln!("PCOMP {pcomp} {params:?}: |dK - FD| / |FD| = {err:.1e}");
            assert!(err < 1e-8, "{err:e}");
        }
    }
}
