//! Sparse symmetric assembly through the DOF map: the pattern is built once, values are then
//! filled in place for stiffness or mass.
//!
//! Element matrices are computed in parallel (rayon), a chunk of elements at a time, and
//! scattered serially in element order, so the assembled values are bit-identical to a
//! serial assembly whatever the number of threads.

use crate::dofmap::DofMap;
use crate::element::{Element, MassKind, MatrixFrame};
use crate::ids::NodeId;
use crate::model::Geometry;
use nalgebra::{DMatrix, Matrix3};
use rayon::prelude::*;

/// Elements whose matrices are computed together before they are scattered (bounds the
/// memory of the element matrices held at once: 4096 x 24 x 24 x 8 bytes = 19 MB for quads).
const CHUNK: usize = 4096;

/// A symmetric sparse matrix stored as its lower triangle in compressed columns, with every
/// diagonal entry present and row indices sorted within each column.
#[derive(Debug, Clone)]
pub struct SparseSym {
    /// Order.
    pub n: usize,
    /// Column pointers (`n + 1`).
    pub col_ptr: Vec<usize>,
    /// Row indices (`>=` the column), sorted per column.
    pub row_idx: Vec<usize>,
    /// Values.
    pub values: Vec<f64>,
}

impl SparseSym {
    /// Position of entry `(i, j)` with `i >= j`, if in the pattern.
    pub fn position(&self, i: usize, j: usize) -> Option<usize> {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        let rows = &self.row_idx[self.col_ptr[j]..self.col_ptr[j + 1]];
        rows.binary_search(&i).ok().map(|k| self.col_ptr[j] + k)
    }

    /// Entry `(i, j)` (zero outside the pattern).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.position(i, j).map_or(0.0, |p| self.values[p])
    }

    /// The diagonal.
    pub fn diagonal(&self) -> Vec<f64> {
        (0..self.n).map(|j| self.values[self.col_ptr[j]]).collect()
    }

    /// `y = A x` for the full symmetric matrix.
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        y.iter_mut().for_each(|v| *v = 0.0);
        for j in 0..self.n {
            let xj = x[j];
            let mut acc = 0.0;
            for p in self.col_ptr[j]..self.col_ptr[j + 1] {
                let i = self.row_idx[p];
                let a = self.values[p];
                if i == j {
                    acc += a * xj;
                } else {
                    acc += a * x[i];
                    y[i] += a * xj;
                }
            }
            y[j] += acc;
        }
    }

    /// The principal submatrix on the kept indices: `new_of_old[i]` is the new index of `i`,
    /// or `usize::MAX` to drop it; the kept new indices must increase with the old ones and
    /// number `n`. Values are copied, not recomputed.
    pub fn restrict(&self, new_of_old: &[usize], n: usize) -> SparseSym {
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::with_capacity(self.row_idx.len());
        let mut values = Vec::with_capacity(self.values.len());
        col_ptr.push(0);
        for j in 0..self.n {
            if new_of_old[j] == usize::MAX {
                continue;
            }
            for p in self.col_ptr[j]..self.col_ptr[j + 1] {
                let i = new_of_old[self.row_idx[p]];
                if i != usize::MAX {
                    row_idx.push(i);
                    values.push(self.values[p]);
                }
            }
            col_ptr.push(row_idx.len());
        }
        debug_assert_eq!(col_ptr.len(), n + 1);
        SparseSym {
            n,
            col_ptr,
            row_idx,
            values,
        }
    }

    /// A copy with the same pattern and `self - s * other` as values (same pattern required).
    pub fn shifted(&self, s: f64, other: &SparseSym) -> SparseSym {
        let mut out = self.clone();
        for (v, o) in out.values.iter_mut().zip(&other.values) {
            *v -= s * o;
        }
        out
    }
}

/// Which matrix to fill.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MatrixKind {
    /// Stiffness.
    Stiffness,
    /// Mass of the given kind.
    Mass(MassKind),
}

/// The element g DOFs and their frame rotations, computed once.
pub struct Assembler {
    elem_dofs: Vec<Vec<usize>>,
    /// basic_from_cd per node, `None` where it is the identity.
    node_rot: Vec<Option<Matrix3<f64>>>,
    pattern: SparseSym,
}

impl Assembler {
    /// Build the sparsity pattern of the f-set matrices for these elements.
    pub fn new(map: &DofMap, elements: &[Box<dyn Element>], geometry: &Geometry) -> Assembler {
        let node_rot: Vec<Option<Matrix3<f64>>> = map
            .nodes
            .iter()
            .map(|n| {
                geometry
                    .displacement_frame(*n)
                    .map(|f| f.basic_from_local)
                    .filter(|r| (r - Matrix3::identity()).amax() > 0.0)
            })
            .collect();
        let elem_dofs: Vec<Vec<usize>> = elements
            .iter()
            .map(|e| {
                e.nodes()
                    .iter()
                    .flat_map(|n| {
                        let base = 6 * map.node_index(*n).unwrap_or(usize::MAX / 12);
                        (0..6).map(move |d| base + d)
                    })
                    .collect()
            })
            .collect();
        let nf = map.n_f();
        let mut cols: Vec<Vec<usize>> = (0..nf).map(|j| vec![j]).collect();
        let mut fs: Vec<usize> = Vec::new();
        for dofs in &elem_dofs {
            fs.clear();
            for &g in dofs {
                fs.extend(map.terms(g).iter().map(|(f, _)| *f as usize));
            }
            fs.sort_unstable();
            fs.dedup();
            for (a, &j) in fs.iter().enumerate() {
                cols[j].extend_from_slice(&fs[a..]);
            }
        }
        let mut col_ptr = Vec::with_capacity(nf + 1);
        let mut row_idx = Vec::new();
        col_ptr.push(0);
        for mut c in cols {
            c.sort_unstable();
            c.dedup();
            row_idx.extend(c);
            col_ptr.push(row_idx.len());
        }
        let nnz = row_idx.len();
        Assembler {
            elem_dofs,
            node_rot,
            pattern: SparseSym {
                n: nf,
                col_ptr,
                row_idx,
                values: vec![0.0; nnz],
            },
        }
    }

    /// The assembler of a map that constrains some of this one's f-set DOFs more (see
    /// [`SparseSym::restrict`] for `new_of_old`): the element DOFs are g indices and stay, the
    /// pattern is restricted (the same pattern [`Assembler::new`] builds for that map).
    pub fn restrict(self, new_of_old: &[usize], n: usize) -> Assembler {
        Assembler {
            pattern: self.pattern.restrict(new_of_old, n),
            ..self
        }
    }

    /// Assemble a matrix; also returns `K_fg * u0` (the load of enforced displacements) when
    /// the map has enforced values.
    pub fn assemble(&self, map: &DofMap, elements: &[Box<dyn Element>], kind: MatrixKind) -> (SparseSym, Vec<f64>) {
        self.assemble_with(map, elements, kind, true)
    }

    /// [`Assembler::assemble`], with the element matrices computed in parallel or serially
    /// (the result is the same to the bit: the scatter order is fixed).
    pub fn assemble_with(
        &self,
        map: &DofMap,
        elements: &[Box<dyn Element>],
        kind: MatrixKind,
        parallel: bool,
    ) -> (SparseSym, Vec<f64>) {
        let mut a = self.pattern.clone();
        let mut enforced = vec![0.0; map.n_f()];
        let with_u0 = kind == MatrixKind::Stiffness && map.has_enforced();
        let pairs: Vec<(&dyn Element, &[usize])> = elements
            .iter()
            .zip(&self.elem_dofs)
            .map(|(e, d)| (e.as_ref(), d.as_slice()))
            .collect();
        for chunk in pairs.chunks(CHUNK) {
            let compute = |&(e, dofs): &(&dyn Element, &[usize])| self.element_matrix(e, dofs, kind);
            let mats: Vec<Option<DMatrix<f64>>> = if parallel {
                chunk.par_iter().map(compute).collect()
            } else {
                chunk.iter().map(compute).collect()
            };
            for ((_, dofs), buf) in chunk.iter().zip(mats) {
                let Some(buf) = buf else {
                    continue;
                };
                for (jl, &gj) in dofs.iter().enumerate() {
                    let tj = map.terms(gj);
                    let u0j = map.constant(gj);
                    for (il, &gi) in dofs.iter().enumerate() {
                        let v = buf[(il, jl)];
                        if v == 0.0 {
                            continue;
                        }
                        let ti = map.terms(gi);
                        for &(fi, ci) in ti {
                            if with_u0 && u0j != 0.0 {
                                enforced[fi as usize] += ci * v * u0j;
                            }
                            // Only the lower triangle is stored: the full matrix entry (fi, fj)
                            // with fi >= fj collects every element entry that maps to it.
                            for &(fj, cj) in tj.iter().filter(|(fj, _)| fi >= *fj) {
                                if let Some(p) = a.position(fi as usize, fj as usize) {
                                    a.values[p] += ci * cj * v;
                                }
                            }
                        }
                    }
                }
            }
        }
        (a, enforced)
    }

    /// One element's matrix in the nodes' frames, or `None` when it has none of this kind.
    fn element_matrix(&self, e: &dyn Element, dofs: &[usize], kind: MatrixKind) -> Option<DMatrix<f64>> {
        let n = dofs.len();
        let mut buf = DMatrix::zeros(n, n);
        let present = match kind {
            MatrixKind::Stiffness => {
                if !e.has_stiffness() {
                    return None;
                }
                e.stiffness(&mut buf);
                true
            }
            MatrixKind::Mass(mk) => e.mass(mk, &mut buf),
        };
        if !present {
            return None;
        }
        if e.frame() == MatrixFrame::Basic {
            self.to_nodal_frames(dofs, &mut buf);
        }
        Some(buf)
    }

    /// Rotate an element matrix from basic to the nodes' displacement frames in place:
    /// `k_cd = T^T k_basic T` with `T = diag(basic_from_cd)` per node (translations and
    /// rotations).
    fn to_nodal_frames(&self, dofs: &[usize], k: &mut DMatrix<f64>) {
        let nn = dofs.len() / 6;
        let rots: Vec<Option<Matrix3<f64>>> = (0..nn).map(|a| self.node_rot[dofs[6 * a] / 6]).collect();
        rotate_to_nodal_frames(&rots, k);
    }
}

/// `k <- T^T k T` with `T = diag(R_a, R_a)` per node `a` (`None`: identity).
fn rotate_to_nodal_frames(rots: &[Option<Matrix3<f64>>], k: &mut DMatrix<f64>) {
    if rots.iter().all(Option::is_none) {
        return;
    }
    let n = k.nrows();
    let mut t = DMatrix::<f64>::identity(n, n);
    for (a, r) in rots.iter().enumerate() {
        if let Some(r) = r {
            t.view_mut((6 * a, 6 * a), (3, 3)).copy_from(r);
            t.view_mut((6 * a + 3, 6 * a + 3), (3, 3)).copy_from(r);
        }
    }
    let out = t.transpose() * &*k * &t;
    k.copy_from(&out);
}

/// One element's matrix of `kind` in its nodes' displacement frames, as the assembler
/// scatters it (`None`: the element has none of that kind). Sensitivities build element
/// derivative matrices from these.
pub fn element_matrix_in_frames(geometry: &Geometry, e: &dyn Element, kind: MatrixKind) -> Option<DMatrix<f64>> {
    let nodes = e.nodes();
    let n = 6 * nodes.len();
    let mut k = DMatrix::zeros(n, n);
    let present = match kind {
        MatrixKind::Stiffness => {
            if !e.has_stiffness() {
                return None;
            }
            e.stiffness(&mut k);
            true
        }
        MatrixKind::Mass(mk) => e.mass(mk, &mut k),
    };
    if !present {
        return None;
    }
    element_to_nodal_frames(geometry, e, &mut k);
    Some(k)
}

/// Rotate a matrix of element `e` (in the frame of [`Element::frame`]) to its nodes'
/// displacement frames, as the assembler does.
pub fn element_to_nodal_frames(geometry: &Geometry, e: &dyn Element, k: &mut DMatrix<f64>) {
    if e.frame() == MatrixFrame::Basic {
        let rots: Vec<Option<Matrix3<f64>>> = e
            .nodes()
            .iter()
            .map(|nd| {
                geometry
                    .displacement_frame(*nd)
                    .map(|f| f.basic_from_local)
                    .filter(|r| (r - Matrix3::identity()).amax() > 0.0)
            })
            .collect();
        rotate_to_nodal_frames(&rots, k);
    }
}

/// The g-set index of each of an element's DOFs (6 per node, in node order; `None` for a
/// node the map does not have).
fn element_g_dofs<'a>(map: &'a DofMap, nodes: &'a [NodeId]) -> impl Iterator<Item = Option<usize>> + 'a {
    nodes.iter().flat_map(move |nd| {
        let base = map.node_index(*nd).map(|i| 6 * i);
        (0..6).map(move |d| base.map(|b| b + d))
    })
}

/// An f-set vector `v` on the DOFs of an element with `nodes` (through the map's constraint
/// terms), in the order of [`element_matrix_in_frames`].
pub fn gather_element(map: &DofMap, nodes: &[NodeId], v: &[f64]) -> Vec<f64> {
    element_g_dofs(map, nodes)
        .map(|g| {
            g.map_or(0.0, |g| {
                map.terms(g)
                    .iter()
                    .map(|(f, c)| c * v.get(*f as usize).copied().unwrap_or(0.0))
                    .sum()
            })
        })
        .collect()
}

/// Add an element-DOF vector `ve` (order of [`element_matrix_in_frames`]) into the f-set
/// vector `out`: the transpose of [`gather_element`].
pub fn scatter_element(map: &DofMap, nodes: &[NodeId], ve: &[f64], out: &mut [f64]) {
    for (g, v) in element_g_dofs(map, nodes).zip(ve) {
        if let Some(g) = g {
            for &(f, c) in map.terms(g) {
                if let Some(o) = out.get_mut(f as usize) {
                    *o += c * v;
                }
            }
        }
    }
}

/// `a^T K_e b`: the bilinear form of one element's stiffness (in its nodes' displacement
/// frames, as assembled) with two f-set vectors of `map` (the element's g DOFs through the
/// map's constraint terms). Sensitivities contract element derivative matrices this way,
/// without assembling them.
pub fn element_stiffness_form(map: &DofMap, geometry: &Geometry, e: &dyn Element, a: &[f64], b: &[f64]) -> f64 {
    let Some(k) = element_matrix_in_frames(geometry, e, MatrixKind::Stiffness) else {
        return 0.0;
    };
    element_form(map, e.nodes(), &k, a, b)
}

/// `a^T G^T k G b`: the bilinear form of an element-DOF matrix `k` (a stiffness, a mass or a
/// derivative of one) with two f-set vectors.
pub fn element_form(map: &DofMap, nodes: &[NodeId], k: &DMatrix<f64>, a: &[f64], b: &[f64]) -> f64 {
    let (ae, be) = (gather_element(map, nodes, a), gather_element(map, nodes, b));
    let kb = k * nalgebra::DVector::from_vec(be);
    ae.iter().zip(kb.iter()).map(|(x, y)| x * y).sum()
}
