//! The mass of a structure: its f-set mass matrix and its rigid-body mass properties.

use super::Structure;
use crate::assembly::{MatrixKind, SparseSym};
use crate::element::{Element, MassKind};
use crate::model::Geometry;
use nalgebra::{DMatrix, Matrix3, Vector3};

impl Structure {
    /// The f-set mass matrix (WTMASS applied), on the stiffness pattern.
    pub fn mass_matrix(&self, kind: MassKind) -> SparseSym {
        let (mut m, _) = self
            .assembler
            .assemble(&self.map, &self.elements, MatrixKind::Mass(kind));
        if self.wtmass != 1.0 {
            m.values.iter_mut().for_each(|v| *v *= self.wtmass);
        }
        m
    }

    /// The rigid-body mass properties of the whole model about the basic origin, from every
    /// element's mass matrix (constrained DOFs included, WTMASS applied): the 6x6 matrix
    /// `R^T M R` with `R` the rigid-body motions (Nastran's grid point weight generator).
    pub fn rigid_body_mass(&self, kind: MassKind) -> nalgebra::Matrix6<f64> {
        rigid_body_mass(&self.elements, &self.geometry, kind) * self.wtmass
    }

    /// Mass in each basic direction and the centre of gravity seen by each (basic), from
    /// [`Structure::rigid_body_mass`], as Nastran's grid point weight generator reports them:
    /// `(mass_xyz, cg)` where `cg[d]` is the centre of gravity of the mass that moves in
    /// direction `d` (`None` where that direction carries no mass; scalar masses such as
    /// CMASS2 on component 3 only move in z).
    pub fn mass_and_cg(&self, kind: MassKind) -> ([f64; 3], [Option<[f64; 3]>; 3]) {
        let m = self.rigid_body_mass(kind);
        let mass = [m[(0, 0)], m[(1, 1)], m[(2, 2)]];
        let cg = |d: usize| -> Option<[f64; 3]> {
            let md = mass[d];
            (md.abs() > 0.0).then(|| match d {
                0 => [f64::NAN, -m[(0, 5)] / md, m[(0, 4)] / md],
                1 => [m[(1, 5)] / md, f64::NAN, -m[(1, 3)] / md],
                _ => [-m[(2, 4)] / md, m[(2, 3)] / md, f64::NAN],
            })
        };
        (mass, [cg(0), cg(1), cg(2)])
    }
}

/// The rigid-body mass properties of `elements` about the basic origin (before WTMASS): the
/// 6x6 matrix `R^T M R` with `R` the rigid-body motions, Nastran's grid point weight
/// generator ([`Structure::rigid_body_mass`] applies WTMASS). Needs no constraints or factor:
/// a built model's elements and geometry are enough.
pub fn rigid_body_mass(elements: &[Box<dyn Element>], geometry: &Geometry, kind: MassKind) -> nalgebra::Matrix6<f64> {
    let mut out = nalgebra::Matrix6::zeros();
    let mut buf = DMatrix::zeros(0, 0);
    for e in elements.iter() {
        let n = 6 * e.nodes().len();
        buf.resize_mut(n, n, 0.0);
        buf.fill(0.0);
        if !e.mass(kind, &mut buf) {
            continue;
        }
        let mut r = DMatrix::zeros(n, 6);
        for (a, node) in e.nodes().iter().enumerate() {
            let p = geometry.position(*node).unwrap_or_else(Vector3::zeros);
            // Rigid motion in basic: translation t and rotation w give u = t + w x p.
            let mut rb = nalgebra::Matrix6::<f64>::identity();
            rb[(0, 4)] = p.z;
            rb[(0, 5)] = -p.y;
            rb[(1, 3)] = -p.z;
            rb[(1, 5)] = p.x;
            rb[(2, 3)] = p.y;
            rb[(2, 4)] = -p.x;
            if e.frame() == crate::element::MatrixFrame::NodalGlobal {
                // Element DOFs are in the node's CD frame: u_cd = R^T u_basic.
                let cd = geometry
                    .displacement_frame(*node)
                    .map_or(Matrix3::identity(), |f| f.basic_from_local);
                let mut t = nalgebra::Matrix6::<f64>::zeros();
                t.fixed_view_mut::<3, 3>(0, 0).copy_from(&cd.transpose());
                t.fixed_view_mut::<3, 3>(3, 3).copy_from(&cd.transpose());
                rb = t * rb;
            }
            r.view_mut((6 * a, 0), (6, 6)).copy_from(&rb);
        }
        let m6 = r.transpose() * &buf * &r;
        for i in 0..6 {
            for j in 0..6 {
                out[(i, j)] += m6[(i, j)];
            }
        }
    }
    out
}
