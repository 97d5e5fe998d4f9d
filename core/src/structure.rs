//! A structure ready to solve: elements built, constraints applied (AUTOSPC included),
//! stiffness assembled and factored once.

use crate::assembly::{Assembler, MatrixKind, SparseSym};
use crate::dof::Dof;
use crate::dofmap::{ConstraintKind, DofMap};
use crate::element::{Element, MassKind};
use crate::error::{DofRef, ModelError, SolveError};
use crate::factor::{DEFAULT_MAX_RATIO, Factor, PivotProblem};
use crate::ids::NodeId;
use crate::model::{Geometry, Load, Model};
use faer::Mat;
use nalgebra::{DMatrix, Matrix3, Vector3};
use std::collections::BTreeMap;
use std::sync::Arc;

/// Choices for building and solving a structure.
#[derive(Debug, Clone)]
pub struct SolveOptions {
    /// The SPC set to apply (case control `SPC =`).
    pub spc_set: Option<u32>,
    /// The MPC set to apply (case control `MPC =`).
    pub mpc_set: Option<u32>,
    /// Constrain DOFs that carry no stiffness (Nastran's AUTOSPC); on by default.
    pub autospc: bool,
    /// AUTOSPC threshold: an eigenvalue of a node's 3x3 translation or rotation block below
    /// this fraction of the block's largest is singular (Nastran's EPZERO-like 1e-8).
    pub autospc_eps: f64,
    /// Pivot ratio above which a DOF is singular (Nastran's MAXRATIO, 1e7).
    pub max_ratio: f64,
    /// Reference DOFs held fixed for this solution (Nastran's SUPORT r-set: a free-free
    /// structure is solved restrained at these DOFs).
    pub reference_dofs: Vec<DofRef>,
}

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions {
            spc_set: None,
            mpc_set: None,
            autospc: true,
            autospc_eps: 1e-8,
            max_ratio: DEFAULT_MAX_RATIO,
            reference_dofs: Vec::new(),
        }
    }
}

impl SolveOptions {
    /// Options from the model's PARAMs: `AUTOSPC` (YES/NO) and `MAXRATIO`.
    pub fn from_params(model: &Model) -> SolveOptions {
        let mut o = SolveOptions::default();
        if let Some(crate::card::Field::Str(v)) = model.params.get("AUTOSPC") {
            o.autospc = v != "NO";
        }
        let r = model.param_real("MAXRATIO", o.max_ratio);
        if r > 1.0 {
            o.max_ratio = r;
        }
        o
    }
}

/// Displacements of every node DOF in the node's displacement frame (CD).
#[derive(Debug, Clone)]
pub struct Displacements {
    nodes: Arc<Vec<NodeId>>,
    index: Arc<BTreeMap<NodeId, usize>>,
    /// Values, 6 per node in node order.
    pub values: Vec<f64>,
}

impl Displacements {
    /// The displacement of one DOF (0 for an unknown node).
    pub fn get(&self, node: NodeId, dof: Dof) -> f64 {
        self.index.get(&node).map_or(0.0, |i| self.values[6 * i + dof.index()])
    }

    /// Translation of a node.
    pub fn translation(&self, node: NodeId) -> [f64; 3] {
        [
            self.get(node, Dof::Ux),
            self.get(node, Dof::Uy),
            self.get(node, Dof::Uz),
        ]
    }

    /// Rotation of a node.
    pub fn rotation(&self, node: NodeId) -> [f64; 3] {
        [
            self.get(node, Dof::Rx),
            self.get(node, Dof::Ry),
            self.get(node, Dof::Rz),
        ]
    }

    /// Nodes in order.
    pub fn nodes(&self) -> &[NodeId] {
        &self.nodes
    }
}

/// A structure assembled and factored for a choice of constraints.
pub struct Structure {
    /// The DOF map (g-set to f-set).
    pub map: DofMap,
    /// Built elements.
    pub elements: Vec<Box<dyn Element>>,
    /// Resolved geometry.
    pub geometry: Geometry,
    assembler: Assembler,
    /// The f-set stiffness.
    pub k: SparseSym,
    enforced_load: Vec<f64>,
    factor: Factor,
    /// DOFs constrained automatically (AUTOSPC), reported to the user.
    pub autospc: Vec<DofRef>,
    loads: BTreeMap<u32, Vec<Load>>,
    node_index: Arc<BTreeMap<NodeId, usize>>,
    wtmass: f64,
}

impl std::fmt::Debug for Structure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Structure {{ g: {}, f: {}, elements: {} }}",
            self.map.n_g(),
            self.map.n_f(),
            self.elements.len()
        )
    }
}

fn pivot_error(map: &DofMap, p: PivotProblem) -> SolveError {
    let name = |v: Vec<(usize, f64)>| -> Vec<(DofRef, f64)> {
        v.into_iter()
            .take(20)
            .map(|(f, r)| (map.dof_ref(map.f_to_g[f]), r))
            .collect()
    };
    match p {
        PivotProblem::Singular(v) => SolveError::Mechanism { dofs: name(v) },
        PivotProblem::Negative(v) => SolveError::Indefinite { dofs: name(v) },
        PivotProblem::OutOfMemory => SolveError::OutOfMemory { n: map.n_f() },
        PivotProblem::Memory(e) => SolveError::Memory(e),
    }
}

impl Structure {
    /// Build, constrain, assemble and factor.
    pub fn new(model: &Model, options: &SolveOptions) -> Result<Structure, SolveError> {
        let geometry = model.geometry()?;
        let elements = model.build_elements(&geometry)?;
        let mut fixed: Vec<usize> = Vec::new();
        for d in &options.reference_dofs {
            let ni = model
                .nodes
                .keys()
                .position(|n| *n == d.node)
                .ok_or_else(|| SolveError::Request(format!("reference DOF {d}: the grid is not defined")))?;
            fixed.push(6 * ni + d.dof.index());
        }
        let mut map = DofMap::new(model, options.spc_set, options.mpc_set, &fixed)?;
        let mut assembler = Assembler::new(&map, &elements, &geometry);
        let (mut k, mut enforced_load) = assembler.assemble(&map, &elements, MatrixKind::Stiffness);
        let mut autospc = Vec::new();
        if options.autospc {
            let auto = find_singular_dofs(&map, &k, options.autospc_eps);
            if !auto.is_empty() {
                autospc = auto.iter().map(|g| map.dof_ref(*g)).collect();
                let mut all = fixed.clone();
                all.extend(&auto);
                map = DofMap::new(model, options.spc_set, options.mpc_set, &all)?;
                assembler = Assembler::new(&map, &elements, &geometry);
                (k, enforced_load) = assembler.assemble(&map, &elements, MatrixKind::Stiffness);
            }
        }
        let factor = Factor::new(&k, options.max_ratio, true).map_err(|p| pivot_error(&map, p))?;
        let node_index = Arc::new(map.nodes.iter().enumerate().map(|(i, n)| (*n, i)).collect());
        Ok(Structure {
            map,
            elements,
            geometry,
            assembler,
            k,
            enforced_load,
            factor,
            autospc,
            loads: model.loads.clone(),
            node_index,
            wtmass: model.param_real("WTMASS", 1.0),
        })
    }

    /// The stiffness factor.
    pub fn factor(&self) -> &Factor {
        &self.factor
    }

    /// Number of solver (f-set) DOFs.
    pub fn n_f(&self) -> usize {
        self.map.n_f()
    }

    /// The g-set load vector of a load set (FORCE, MOMENT, LOAD combinations), in the nodes'
    /// displacement frames.
    pub fn load_vector(&self, set: u32) -> Result<Vec<f64>, SolveError> {
        let mut p = vec![0.0; self.map.n_g()];
        self.add_load(set, 1.0, &mut p, 0)?;
        Ok(p)
    }

    fn add_load(&self, set: u32, scale: f64, p: &mut [f64], depth: usize) -> Result<(), SolveError> {
        if depth > 16 {
            return Err(SolveError::Request(format!(
                "load set {set}: LOAD combinations nest too deep (a cycle?)"
            )));
        }
        let entries = self.loads.get(&set).ok_or_else(|| {
            SolveError::Request(format!(
                "load set {set} is not defined (no FORCE, MOMENT or LOAD with SID {set})"
            ))
        })?;
        for l in entries {
            match l {
                Load::Nodal {
                    node,
                    cid,
                    moment,
                    vector,
                    source,
                } => {
                    let err = |m: String| {
                        SolveError::Model(ModelError::Card {
                            source_loc: source.clone(),
                            card: if *moment { "MOMENT".into() } else { "FORCE".into() },
                            id: Some(set as i64),
                            message: m,
                        })
                    };
                    let frame = self
                        .geometry
                        .frame(*cid)
                        .ok_or_else(|| err(format!("refers to {cid}, which is not defined")))?;
                    let ni = self
                        .map
                        .node_index(*node)
                        .ok_or_else(|| err(format!("refers to {node}, which is not defined")))?;
                    let cd = self
                        .geometry
                        .displacement_frame(*node)
                        .map_or(Matrix3::identity(), |f| f.basic_from_local);
                    let v = cd.transpose() * frame.to_basic_vector(&Vector3::from(*vector));
                    let off = if *moment { 3 } else { 0 };
                    for k in 0..3 {
                        p[6 * ni + off + k] += scale * v[k];
                    }
                }
                Load::Combination { scale: s, parts, .. } => {
                    for (si, li) in parts {
                        self.add_load(*li, scale * s * si, p, depth + 1)?;
                    }
                }
            }
        }
        Ok(())
    }

    /// Solve for g-set load vectors (one per column); returns g-set displacements.
    pub fn solve_loads(&self, loads_g: &[Vec<f64>]) -> Vec<Displacements> {
        let nf = self.map.n_f();
        let mut out = Vec::with_capacity(loads_g.len());
        for chunk in loads_g.chunks(64) {
            let mut b = Mat::<f64>::zeros(nf, chunk.len());
            for (j, p) in chunk.iter().enumerate() {
                let pf = self.map.reduce(p);
                for i in 0..nf {
                    b[(i, j)] = pf[i] - self.enforced_load[i];
                }
            }
            self.factor.solve_in_place(b.as_mut());
            for j in 0..chunk.len() {
                let uf: Vec<f64> = (0..nf).map(|i| b[(i, j)]).collect();
                out.push(self.displacements(self.map.expand(&uf, true)));
            }
        }
        out
    }

    fn displacements(&self, values: Vec<f64>) -> Displacements {
        Displacements {
            nodes: Arc::new(self.map.nodes.clone()),
            index: self.node_index.clone(),
            values,
        }
    }

    /// Wrap g-set values as displacements.
    pub fn displacements_from_g(&self, values: Vec<f64>) -> Displacements {
        self.displacements(values)
    }

    /// Static solutions for load sets, in order.
    pub fn solve_static(&self, load_sets: &[u32]) -> Result<Vec<Displacements>, SolveError> {
        let loads: Vec<Vec<f64>> = load_sets
            .iter()
            .map(|s| self.load_vector(*s))
            .collect::<Result<_, _>>()?;
        Ok(self.solve_loads(&loads))
    }

    /// Flexibility: entry (i, j) is the displacement of `outputs[i]` under a unit load at
    /// `loads[j]` (forces for translations, moments for rotations), all from one factor.
    pub fn flexibility(&self, loads: &[DofRef], outputs: &[DofRef]) -> Result<DMatrix<f64>, SolveError> {
        let g_of = |d: &DofRef| {
            self.map
                .g_index(d.node, d.dof)
                .ok_or_else(|| SolveError::Request(format!("flexibility at {d}: the node is not defined")))
        };
        let lg: Vec<usize> = loads.iter().map(g_of).collect::<Result<_, _>>()?;
        let og: Vec<usize> = outputs.iter().map(g_of).collect::<Result<_, _>>()?;
        for (d, g) in loads.iter().zip(&lg) {
            if self.map.terms(*g).is_empty() {
                return Err(SolveError::Request(format!(
                    "flexibility: a unit load at {d} acts on a constrained DOF and moves nothing; choose a free DOF"
                )));
            }
        }
        let nf = self.map.n_f();
        let (n_out, n_in) = (outputs.len(), loads.len());
        crate::memory::check(
            || format!("the {n_out} x {n_in} flexibility matrix (with its {nf} x 64 solve block)"),
            crate::memory::dense_f64(n_out, n_in).saturating_add(crate::memory::dense_f64(nf, 64.min(n_in))),
        )?;
        let mut c = DMatrix::zeros(outputs.len(), loads.len());
        for (c0, chunk) in lg.chunks(64).enumerate() {
            let mut b = Mat::<f64>::zeros(nf, chunk.len());
            for (j, g) in chunk.iter().enumerate() {
                for (f, coef) in self.map.terms(*g) {
                    b[(*f as usize, j)] += coef;
                }
            }
            self.factor.solve_in_place(b.as_mut());
            for j in 0..chunk.len() {
                for (i, g) in og.iter().enumerate() {
                    c[(i, c0 * 64 + j)] = self
                        .map
                        .terms(*g)
                        .iter()
                        .map(|(f, coef)| coef * b[(*f as usize, j)])
                        .sum();
                }
            }
        }
        Ok(c)
    }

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
        let mut out = nalgebra::Matrix6::zeros();
        let mut buf = DMatrix::zeros(0, 0);
        for e in &self.elements {
            let n = 6 * e.nodes().len();
            buf.resize_mut(n, n, 0.0);
            buf.fill(0.0);
            if !e.mass(kind, &mut buf) {
                continue;
            }
            let mut r = DMatrix::zeros(n, 6);
            for (a, node) in e.nodes().iter().enumerate() {
                let p = self.geometry.position(*node).unwrap_or_else(Vector3::zeros);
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
                    let cd = self
                        .geometry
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
        out * self.wtmass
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

    /// How each constrained DOF was constrained.
    pub fn constraint_kinds(&self) -> Vec<(DofRef, ConstraintKind)> {
        self.map
            .constrained
            .iter()
            .map(|(g, k)| (self.map.dof_ref(*g), *k))
            .collect()
    }
}

/// DOFs with no stiffness: per node, the 3x3 translation and rotation blocks of the free DOFs
/// are checked; each eigen-direction below `eps` times the block's largest eigenvalue (or a
/// block of zeros) constrains the free DOF most aligned with it.
fn find_singular_dofs(map: &DofMap, k: &SparseSym, eps: f64) -> Vec<usize> {
    let max_diag = k.diagonal().iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let mut out = Vec::new();
    for ni in 0..map.nodes.len() {
        for base in [0usize, 3] {
            let dofs: Vec<(usize, usize)> = (0..3)
                .filter_map(|d| map.simple_f(6 * ni + base + d).map(|f| (6 * ni + base + d, f)))
                .collect();
            if dofs.is_empty() {
                continue;
            }
            let n = dofs.len();
            let mut b = DMatrix::zeros(n, n);
            for (a, (_, fa)) in dofs.iter().enumerate() {
                for (c, (_, fc)) in dofs.iter().enumerate() {
                    b[(a, c)] = k.get(*fa, *fc);
                }
            }
            let scale = b.amax();
            if scale <= 1e-14 * max_diag || scale == 0.0 {
                out.extend(dofs.iter().map(|(g, _)| *g));
                continue;
            }
            let e = b.symmetric_eigen();
            let lmax = e.eigenvalues.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let mut taken = vec![false; n];
            for (idx, lam) in e.eigenvalues.iter().enumerate() {
                if lam.abs() <= eps * lmax {
                    let v = e.eigenvectors.column(idx);
                    let pick = (0..n)
                        .filter(|a| !taken[*a])
                        .max_by(|a, c| v[*a].abs().total_cmp(&v[*c].abs()));
                    if let Some(a) = pick {
                        taken[a] = true;
                        out.push(dofs[a].0);
                    }
                }
            }
        }
    }
    out.sort_unstable();
    out
}
