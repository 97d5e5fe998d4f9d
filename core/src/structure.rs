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
        let timer = StageTimer::from_env();
        let geometry = model.geometry()?;
        let elements = build_elements(model, &geometry)?;
        let mut fixed: Vec<usize> = Vec::new();
        for d in &options.reference_dofs {
            let ni = model
                .nodes
                .keys()
                .position(|n| *n == d.node)
                .ok_or_else(|| SolveError::Request(format!("reference DOF {d}: the grid is not defined")))?;
            fixed.push(6 * ni + d.dof.index());
        }
        timer.lap("geometry and elements");
        let mut map = DofMap::new(model, options.spc_set, options.mpc_set, &fixed)?;
        let mut assembler = Assembler::new(&map, &elements, &geometry);
        timer.lap("DOF map and pattern");
        let (mut k, mut enforced_load) = assembler.assemble(&map, &elements, MatrixKind::Stiffness);
        timer.lap("assembly");
        let mut autospc = Vec::new();
        if options.autospc {
            let auto = find_singular_dofs(&map, &k, options.autospc_eps);
            if !auto.is_empty() {
                autospc = auto.iter().map(|g| map.dof_ref(*g)).collect();
                let mut all = fixed.clone();
                all.extend(&auto);
                let reduced = DofMap::new(model, options.spc_set, options.mpc_set, &all)?;
                (assembler, k, enforced_load) = reduce_autospc(&map, &reduced, assembler, &k, &enforced_load);
                map = reduced;
            }
            timer.lap("AUTOSPC");
        }
        let factor = Factor::new(&k, options.max_ratio, true).map_err(|p| pivot_error(&map, p))?;
        timer.lap("factor");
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
        let timer = StageTimer::from_env();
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
        timer.lap(&format!("solve {} load vectors", loads_g.len()));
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

/// [`Model::build_elements`] with the elements built in parallel (building a shell element
/// computes its stiffness, so this is a large part of `Structure::new`). The elements come
/// back in the same order and are the same to the bit; if any card has a problem, the serial
/// build runs instead and reports every problem exactly as it does.
fn build_elements(model: &Model, geometry: &Geometry) -> Result<Vec<Box<dyn Element>>, ModelError> {
    use rayon::prelude::*;
    let ctx = crate::element::BuildContext { model, geometry };
    let cards: Vec<&crate::card::Card> = model.elements.values().collect();
    let built: Option<Vec<Box<dyn Element>>> = cards
        .par_iter()
        .map(|c| {
            let t = crate::element::registry::element_type(&c.name)?;
            let e = (t.build)(c, &ctx).ok()?;
            let nodes = e.nodes();
            let ok = nodes.iter().all(|n| model.nodes.contains_key(n))
                && (0..nodes.len()).all(|a| !nodes[..a].contains(&nodes[a]));
            ok.then_some(e)
        })
        .collect();
    match built {
        Some(v) => Ok(v),
        None => model.build_elements(geometry),
    }
}

/// Stage times of [`Structure::new`] on stderr when `WINGDIV_TIMING` is set (profiling aid;
/// off by default and free when off).
struct StageTimer {
    start: Option<std::cell::Cell<std::time::Instant>>,
}

impl StageTimer {
    fn from_env() -> StageTimer {
        StageTimer {
            start: std::env::var_os("WINGDIV_TIMING").map(|_| std::cell::Cell::new(std::time::Instant::now())),
        }
    }

    fn lap(&self, what: &str) {
        if let Some(t) = &self.start {
            let now = std::time::Instant::now();
            eprintln!("timing: structure: {what}: {:.3} s", (now - t.get()).as_secs_f64());
            t.set(now);
        }
    }
}

/// The AUTOSPC-reduced system from the first assembly: the rows and columns of the DOFs that
/// `reduced` constrains beyond `full` are dropped from the assembled stiffness, the enforced
/// load and the pattern.
///
/// This equals a re-assembly through `reduced` to the bit: AUTOSPC only constrains plain free
/// DOFs (each maps to itself alone), so every entry that survives collects the same element
/// contributions in the same order (the scatter order is fixed), and an MPC that referred to a
/// dropped DOF loses only that term (its other coefficients are accumulated in the same order).
fn reduce_autospc(
    full: &DofMap,
    reduced: &DofMap,
    assembler: Assembler,
    k: &SparseSym,
    enforced: &[f64],
) -> (Assembler, SparseSym, Vec<f64>) {
    // New f index of each old f index (usize::MAX where dropped); both f-sets are in g order,
    // so the new indices increase with the old.
    let mut f_of_g = vec![usize::MAX; full.n_g()];
    for (f, g) in reduced.f_to_g.iter().enumerate() {
        f_of_g[*g] = f;
    }
    let new_of_old: Vec<usize> = full.f_to_g.iter().map(|g| f_of_g[*g]).collect();
    let n = reduced.n_f();
    let enforced_r: Vec<f64> = enforced
        .iter()
        .zip(&new_of_old)
        .filter(|(_, f)| **f != usize::MAX)
        .map(|(v, _)| *v)
        .collect();
    (
        assembler.restrict(&new_of_old, n),
        k.restrict(&new_of_old, n),
        enforced_r,
    )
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::card::{Card, Field};
    use crate::element::BuildContext;
    use crate::generate::bannerman::{BannermanWing, WingDimensions};
    use crate::ids::ElementId;

    /// `CTSTBAR EID G1 G2`: an axial spring along G1-G2 and a torsion spring about the fixed
    /// axis (1, 0.5, 0): every node's rotation block has rank one, so AUTOSPC constrains two
    /// rotations of each node.
    #[derive(Debug)]
    struct TestBar {
        id: ElementId,
        nodes: [NodeId; 2],
        axis: Vector3<f64>,
    }

    impl Element for TestBar {
        fn id(&self) -> ElementId {
            self.id
        }
        fn card(&self) -> &'static str {
            "CTSTBAR"
        }
        fn nodes(&self) -> &[NodeId] {
            &self.nodes
        }
        fn stiffness(&self, k: &mut DMatrix<f64>) {
            let w = Vector3::new(1.0, 0.5, 0.0);
            for (a, b, s) in [(0, 0, 1.0), (6, 6, 1.0), (0, 6, -1.0), (6, 0, -1.0)] {
                for i in 0..3 {
                    for j in 0..3 {
                        k[(a + i, b + j)] += s * 1.0e6 * self.axis[i] * self.axis[j];
                        k[(a + 3 + i, b + 3 + j)] += s * 3.0e4 * w[i] * w[j];
                    }
                }
            }
        }
    }

    fn build(c: &Card, ctx: &BuildContext<'_>) -> Result<Box<dyn Element>, ModelError> {
        let nodes = [NodeId(c.id_field(2, "G1")?), NodeId(c.id_field(3, "G2")?)];
        let d = ctx.position(c, nodes[1])? - ctx.position(c, nodes[0])?;
        Ok(Box::new(TestBar {
            id: ElementId(c.id_field(1, "EID")?),
            nodes,
            axis: d / d.norm(),
        }))
    }

    crate::register_element! {
        crate::ElementType { card: "CTSTBAR", properties: &[], summary: "test bar (structure.rs)", build }
    }

    /// The refined thesis wing (2 x 2 per bay) with its skins, webs and rods replaced by test
    /// bars along their edges (and the quads' diagonals), the root clamp, an enforced
    /// displacement and MPC set 5 that refers to DOFs AUTOSPC constrains.
    fn wing_model() -> Model {
        let dims = WingDimensions {
            span_subdiv: 2,
            chord_subdiv: 2,
            ..WingDimensions::default()
        };
        let cards = BannermanWing::default().refined_cards(&dims);
        let mut m = Model::new();
        let mut eid = 0i64;
        let mut grids = Vec::new();
        for c in cards {
            let nodes: Vec<i64> = match c.name.as_str() {
                "CQUAD4" | "CSHEAR" => (3..=6).filter_map(|i| c.int(i, "G").ok()).collect(),
                "CROD" => (3..=4).filter_map(|i| c.int(i, "G").ok()).collect(),
                _ => {
                    if c.name == "GRID" {
                        grids.push(c.int(1, "ID").expect("grid id"));
                    }
                    m.add_card(c).expect("generated card");
                    continue;
                }
            };
            let mut pairs: Vec<(i64, i64)> = (0..nodes.len())
                .map(|a| (nodes[a], nodes[(a + 1) % nodes.len()]))
                .collect();
            if nodes.len() == 4 {
                pairs.push((nodes[0], nodes[2]));
            } else {
                pairs.truncate(1);
            }
            for (a, b) in pairs {
                eid += 1;
                m.add_card(crate::card!("CTSTBAR", [eid, a, b])).expect("test bar");
            }
        }
        let (g1, g2, g3) = (grids[grids.len() / 2], grids[grids.len() / 3], grids[grids.len() - 1]);
        m.add_card(crate::card!("SPC", [1, g3, 3, 0.01])).expect("spc");
        // u(g1, 6) = 0.5 u(g2, 6) - 0.25 u(g2, 1): R3 carries no stiffness (at g1 too, so the
        // MPC gives g2's R3 none), so AUTOSPC constrains R3 of g2.
        m.add_card(Card::new(
            "MPC",
            vec![
                Field::Int(5),
                Field::Int(g1),
                Field::Int(6),
                Field::Real(1.0),
                Field::Int(g2),
                Field::Int(6),
                Field::Real(-0.5),
                Field::Blank,
                Field::Blank,
                Field::Int(g2),
                Field::Int(1),
                Field::Real(0.25),
            ],
            crate::Source::generated("<test>"),
        ))
        .expect("mpc");
        m
    }

    /// The parallel element build gives the serial build's elements, in order, to the bit;
    /// a problem gives the serial build's errors.
    #[test]
    fn parallel_element_build_equals_serial() {
        let model = wing_model();
        let geometry = model.geometry().expect("geometry");
        let serial = model.build_elements(&geometry).expect("serial");
        let parallel = build_elements(&model, &geometry).expect("parallel");
        assert_eq!(serial.len(), parallel.len());
        for (a, b) in serial.iter().zip(&parallel) {
            assert_eq!((a.id(), a.nodes()), (b.id(), b.nodes()));
            let (mut ka, mut kb) = (DMatrix::zeros(12, 12), DMatrix::zeros(12, 12));
            a.stiffness(&mut ka);
            b.stiffness(&mut kb);
            assert_eq!(bits(ka.as_slice()), bits(kb.as_slice()));
        }
        let mut bad = wing_model();
        bad.add_card(crate::card!("CTSTBAR", [999_999, 1, 987_654]))
            .expect("card");
        bad.add_card(crate::card!("CTSTBAR", [999_998, 1, 1])).expect("card");
        let g = bad.geometry().expect("geometry");
        let (e1, e2) = (build_elements(&bad, &g).err(), bad.build_elements(&g).err());
        assert!(e1.is_some());
        assert_eq!(e1.map(|e| e.to_string()), e2.map(|e| e.to_string()));
    }

    fn bits(v: &[f64]) -> Vec<u64> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    /// The AUTOSPC-reduced system taken from the first assembly equals a second full assembly
    /// through the reduced DOF map (what `Structure::new` did before) bit for bit: stiffness
    /// pattern and values, the enforced-displacement load, the kept assembler, and the solution.
    #[test]
    fn autospc_reduction_equals_reassembly() {
        let model = wing_model();
        let geometry = model.geometry().expect("geometry");
        let elements = model.build_elements(&geometry).expect("elements");
        let options = SolveOptions {
            spc_set: Some(1),
            mpc_set: Some(5),
            ..SolveOptions::default()
        };
        let map = DofMap::new(&model, options.spc_set, options.mpc_set, &[]).expect("map");
        let assembler = Assembler::new(&map, &elements, &geometry);
        let (k, enforced) = assembler.assemble(&map, &elements, MatrixKind::Stiffness);
        let auto = find_singular_dofs(&map, &k, options.autospc_eps);
        assert!(auto.len() > model.nodes.len(), "AUTOSPC constrains {} DOFs", auto.len());
        let reduced = DofMap::new(&model, options.spc_set, options.mpc_set, &auto).expect("reduced map");
        // The MPC's dependent DOF lost its R3 term to AUTOSPC.
        assert!(map.terms(reduced.dependent[0]).len() > reduced.terms(reduced.dependent[0]).len());
        assert!(enforced.iter().any(|v| *v != 0.0));

        // Old path: build and assemble again through the reduced map.
        let old_assembler = Assembler::new(&reduced, &elements, &geometry);
        let (k_old, e_old) = old_assembler.assemble(&reduced, &elements, MatrixKind::Stiffness);
        // New path.
        let (new_assembler, k_new, e_new) = reduce_autospc(&map, &reduced, assembler, &k, &enforced);
        assert_eq!(k_new.n, k_old.n);
        assert_eq!(k_new.col_ptr, k_old.col_ptr);
        assert_eq!(k_new.row_idx, k_old.row_idx);
        assert_eq!(bits(&k_new.values), bits(&k_old.values));
        assert_eq!(bits(&e_new), bits(&e_old));
        // The restricted assembler (kept for mass matrices) assembles the same matrices.
        let (k_again, e_again) = new_assembler.assemble(&reduced, &elements, MatrixKind::Stiffness);
        assert_eq!(k_again.row_idx, k_old.row_idx);
        assert_eq!(bits(&k_again.values), bits(&k_old.values));
        assert_eq!(bits(&e_again), bits(&e_old));

        // And through Structure::new: the same factor, so the same displacements.
        let s = Structure::new(&model, &options).expect("structure");
        assert_eq!(s.autospc.len(), auto.len());
        assert_eq!(bits(&s.k.values), bits(&k_old.values));
        let p: Vec<f64> = (0..reduced.n_g()).map(|g| ((g % 7) as f64 - 3.0) * 1.0e-3).collect();
        let factor = Factor::new(&k_old, options.max_ratio, true).expect("factor");
        let pf = reduced.reduce(&p);
        let mut b = Mat::<f64>::zeros(reduced.n_f(), 1);
        for i in 0..reduced.n_f() {
            b[(i, 0)] = pf[i] - e_old[i];
        }
        factor.solve_in_place(b.as_mut());
        let uf: Vec<f64> = (0..reduced.n_f()).map(|i| b[(i, 0)]).collect();
        let u_old = reduced.expand(&uf, true);
        let u_new = s.solve_loads(&[p]);
        assert_eq!(bits(&u_new[0].values), bits(&u_old));
    }
}
