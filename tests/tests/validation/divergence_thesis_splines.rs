//! The thesis' direct and indirect splines compared on the thesis wing (Bannerman 1978, the
//! "direct" and "indirect" methods of coupling, Fig 4; `shared/BANNERMAN.md`).
//!
//! Wing: the generated thesis wing box (`BannermanWing`, CQUAD2 aluminum skins, root clamped)
//! at forward sweeps 0, 15, 25, 35, 45 deg; lattice `Planform::bannerman` (2 x 6 boxes, bound
//! vortices through the upper spar nodes); aerodynamics thesis-lattice (Eq 17/18, with the
//! aligned-point limit: at 15 deg box 12's control point has box 1's vortex x) and
//! vortex-lattice, symmetry none (the thesis' listing: the right wing alone); Mach 0.
//! U_D = sqrt(2 * 144 q_D / rho) ft/s with q_D in psi, rho = 0.002377 slug/ft^3.
//!
//! Printed: q_D and U_D for each sweep, model and method, and the difference of the methods.
//! Measured (both models): forward sweeps 15..45 deg, direct and indirect within 0.41 % in U_D
//! (15 deg: +0.41 %, 25: +0.17 %, 35: +0.13 %, 45: +-0.04 %); asserted < 1 % (the thesis' Fig 4,
//! lost, is described as the methods nearly equal). At 0 deg the two differ in kind: the indirect
//! method diverges at q_D = 8.243 psi (U_D = 999 ft/s), while with the direct method the lowest
//! roots are complex (13.66 -+ 4.36 i psi) and there is no real positive root: on the unswept box
//! the angle comes only from twist, and the direct method reads it from the nodal rotation
//! about y of the thin skins' plate bending, which the nodal loads themselves rotate locally;
//! asserted as found (indirect diverges, direct has no real positive root) -- reported, not tuned.
//!
//! Also: the load transfer of both splines conserves virtual work, `f . (D u) = (D^T f) . u`,
//! for random u and f (relative 1e-13), and where the power iteration converges it agrees with
//! the robust solver's lowest root (1e-6) -- the lowest root is the dominant one when |q| of
//! every other root is larger.

#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a failed set-up should panic

use wingdiv_aero::divergence::AeroelasticSystem;
use wingdiv_aero::geometry::Planform;
use wingdiv_aero::spline::{Spline, ThesisDirect, ThesisIndirect};
use wingdiv_aero::{Flow, Lattice};
use wingdiv_core::generate::bannerman::{BannermanWing, Skin, SkinElement};
use wingdiv_core::{SolveOptions, Structure};
use wingdiv_elements as _;
use wingdiv_plugins as _;

const RHO_SLUG_FT3: f64 = 0.002377;

fn speed(q_psi: f64) -> f64 {
    (2.0 * 144.0 * q_psi / RHO_SLUG_FT3).sqrt()
}

fn randoms(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        })
        .collect()
}

#[test]
fn direct_and_indirect_methods_on_the_thesis_wing() {
    println!(
        "{:>6} {:>15} {:>14} {:>10} {:>14} {:>10} {:>9}",
        "sweep", "model", "q_D direct", "U_D", "q_D indirect", "U_D", "dU/U"
    );
    for sweep in [0.0, 15.0, 25.0, 35.0, 45.0] {
        let model = BannermanWing {
            sweep_deg: sweep,
            skin: Skin::Aluminum,
            skin_element: SkinElement::Cquad2,
            mass: false,
        }
        .model()
        .unwrap();
        let s = Structure::from_model(
            &model,
            &SolveOptions {
                spc_set: Some(1),
                ..Default::default()
            },
        )
        .unwrap();
        let lat = Lattice::new(vec![Planform::bannerman(sweep).surface().unwrap()]);
        let boxes: Vec<usize> = (0..lat.len()).collect();
        let direct = ThesisDirect::default().build(&s, &lat, &boxes).unwrap();
        let indirect = ThesisIndirect::default().build(&s, &lat, &boxes).unwrap();
        for m in [&direct, &indirect] {
            let u = randoms(m.n_g, 7);
            let f = randoms(lat.len(), 11);
            let a: f64 = f.iter().zip(m.apply_d(&u)).map(|(f, d)| f * d).sum();
            let b: f64 = m.transfer_forces(&f).iter().zip(&u).map(|(p, u)| p * u).sum();
            assert!((a - b).abs() <= 1e-13 * a.abs().max(b.abs()), "virtual work {a} vs {b}");
        }
        for (name, settings) in [
            ("thesis-lattice", serde_json::json!({"aligned_limit": true})),
            ("vortex-lattice", serde_json::json!({})),
        ] {
            let aero = wingdiv_aero::registry::build(name, &settings).unwrap();
            let q = aero.force_matrix(&lat, &Flow::mach(0.0)).unwrap();
            let mut qd = Vec::new();
            for m in [&direct, &indirect] {
                let sys = AeroelasticSystem::new(&s, &m.d, &m.alpha, q.clone()).unwrap();
                let roots = sys.roots().unwrap();
                let Some(q_d) = roots.q_divergence() else {
                    println!(
                        "sweep {sweep} {name}: no divergence; roots {:?}",
                        roots
                            .roots
                            .iter()
                            .take(3)
                            .map(|r| (r.kind, r.q, r.imag))
                            .collect::<Vec<_>>()
                    );
                    qd.push(f64::NAN);
                    continue;
                };
                let p = sys.power_iteration(5000, 1e-12);
                let lowest = roots
                    .roots
                    .iter()
                    .map(|r| r.q.hypot(r.imag))
                    .fold(f64::INFINITY, f64::min);
                if p.converged && p.q > 0.0 && (q_d - lowest).abs() <= 1e-12 * q_d {
                    assert!((p.q / q_d - 1.0).abs() < 1e-6, "power {} vs {q_d}", p.q);
                }
                qd.push(q_d);
            }
            let (ud, ui) = (speed(qd[0]), speed(qd[1]));
            let diff = ud / ui - 1.0;
            println!(
                "{sweep:>6} {name:>15} {:>14.4} {ud:>10.1} {:>14.4} {ui:>10.1} {:>+8.2}%",
                qd[0],
                qd[1],
                100.0 * diff
            );
            if sweep == 0.0 {
                assert!(
                    qd[0].is_nan() && qd[1].is_finite(),
                    "sweep 0: direct {} indirect {}",
                    qd[0],
                    qd[1]
                );
                continue;
            }
            assert!(diff.abs() < 0.01, "sweep {sweep} {name}: direct {ud} vs indirect {ui}");
        }
    }
}
