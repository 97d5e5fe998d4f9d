//! A structure ready to solve: a built model's elements assembled under a choice of
//! constraints (AUTOSPC included) and the stiffness factored once.
//!
//! ```text
//!   BuiltModel ─> DofMap (SPC, MPC, reference DOFs) ─> pattern + values ─> AUTOSPC (autospc)
//!              ─> reduced system cut from the assembly ─> LDL^T factor ─> solves, flexibility,
//!                 loads (loads), mass and rigid-body mass (mass), modes (crate::modes)
//! ```

mod autospc;
mod displacements;
mod loads;
mod mass;
pub use mass::rigid_body_mass;
mod options;

pub use displacements::Displacements;
pub use options::{FactorShift, SolveOptions, mass_kind};

use crate::assembly::{Assembler, MatrixKind, SparseSym};
use crate::dofmap::{ConstraintKind, Constraints, DofMap};
use crate::element::{Element, MassKind};
use crate::error::{DofRef, ModelError, SolveError};
use crate::factor::{Factor, PivotProblem};
use crate::ids::NodeId;
use crate::model::{BuiltModel, Geometry, Model};
use autospc::{find_singular_dofs, reduce_autospc};
use faer::Mat;
use nalgebra::DMatrix;
use std::collections::BTreeMap;
use std::sync::Arc;

/// A structure assembled and factored for a choice of constraints.
pub struct Structure {
    /// The DOF map (g-set to f-set).
    pub map: DofMap,
    /// Built elements (shared with the [`BuiltModel`]).
    pub elements: Arc<Vec<Box<dyn Element>>>,
    /// Resolved geometry (shared with the [`BuiltModel`]).
    pub geometry: Arc<Geometry>,
    assembler: Assembler,
    /// The f-set stiffness.
    pub k: SparseSym,
    enforced_load: Vec<f64>,
    factor: Factor,
    /// DOFs constrained automatically (AUTOSPC), reported to the user.
    pub autospc: Vec<DofRef>,
    /// The model (shared with the [`BuiltModel`]): its loads and element cards.
    model: Arc<Model>,
    node_index: Arc<BTreeMap<NodeId, usize>>,
    wtmass: f64,
    /// The mass matrix gravity loads use (`PARAM COUPMASS`).
    mass_kind: MassKind,
    factor_shift: f64,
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

/// `-1e-3` times the median ratio of the stiffness and mass diagonals (DOFs with both): a
/// shift below the lowest elastic roots of most models, for a free structure.
fn auto_shift(k: &SparseSym, m: &SparseSym) -> f64 {
    let mut ratios: Vec<f64> = k
        .diagonal()
        .iter()
        .zip(m.diagonal())
        .filter(|(k, m)| **k > 0.0 && *m > 0.0)
        .map(|(k, m)| k / m)
        .collect();
    if ratios.is_empty() {
        return -1.0;
    }
    ratios.sort_by(f64::total_cmp);
    -1e-3 * ratios[ratios.len() / 2]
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
    /// A model built on the spot ([`Model::build`]: validated, elements built), then
    /// [`Structure::new`]. For generators and tests; a deck read with
    /// [`crate::bulk::Deck::into_model`] is already built.
    pub fn from_model(model: &Model, options: &SolveOptions) -> Result<Structure, SolveError> {
        let built = model.clone().build()?;
        Structure::new(&built, options)
    }

    /// Constrain, assemble and factor a built model (its elements are shared, not rebuilt).
    pub fn new(built: &BuiltModel, options: &SolveOptions) -> Result<Structure, SolveError> {
        let timer = crate::timing::Stages::start("structure");
        let model: &Model = &built.model;
        let geometry = built.geometry.clone();
        let elements = built.built_elements.clone();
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
        let constraints = |auto: &[usize]| -> Result<DofMap, ModelError> {
            DofMap::with(
                model,
                &Constraints {
                    rigid: &built.rigid,
                    spc_set: options.spc_set,
                    mpc_set: options.mpc_set,
                    enforced: &options.enforced,
                    auto,
                },
            )
        };
        let mut map = constraints(&fixed)?;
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
                let reduced = constraints(&all)?;
                (assembler, k, enforced_load) = reduce_autospc(&map, &reduced, assembler, &k, &enforced_load);
                map = reduced;
            }
            timer.lap("AUTOSPC");
        }
        let mut factor_shift = 0.0;
        let factor = match options.factor_shift {
            None => Factor::new(&k, options.max_ratio, true).map_err(|p| pivot_error(&map, p))?,
            Some(shift) => {
                // A free structure's natural modes: factor K - sigma M (sigma < 0), which is
                // regular when every mechanism carries mass.
                let mass = match shift {
                    FactorShift::Value(_, m) | FactorShift::Auto(m) => m,
                };
                let (mut m, _) = assembler.assemble(&map, &elements, MatrixKind::Mass(mass));
                let wtmass = model.param_real("WTMASS", 1.0);
                m.values.iter_mut().for_each(|v| *v *= wtmass);
                let sigma = match shift {
                    FactorShift::Value(s, _) => s,
                    FactorShift::Auto(_) => auto_shift(&k, &m),
                };
                factor_shift = sigma;
                Factor::new(&k.shifted(sigma, &m), options.max_ratio, true).map_err(|p| pivot_error(&map, p))?
            }
        };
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
            model: built.model.clone(),
            node_index,
            wtmass: model.param_real("WTMASS", 1.0),
            mass_kind: options::mass_kind(model),
            factor_shift,
        })
    }

    /// The stiffness factor.
    pub fn factor(&self) -> &Factor {
        &self.factor
    }

    /// The shift of [`Structure::factor`]: 0 for the stiffness factor, `sigma` for the
    /// factor of `K - sigma M` that [`SolveOptions::factor_shift`] asked for (natural modes of
    /// a free structure; static solutions need 0).
    pub fn factor_shift(&self) -> f64 {
        self.factor_shift
    }

    /// PARAM WTMASS (the factor of every mass matrix).
    pub fn wtmass(&self) -> f64 {
        self.wtmass
    }

    /// Number of solver (f-set) DOFs.
    pub fn n_f(&self) -> usize {
        self.map.n_f()
    }

    /// Solve for g-set load vectors (one per column); returns g-set displacements.
    pub fn solve_loads(&self, loads_g: &[Vec<f64>]) -> Vec<Displacements> {
        let timer = crate::timing::Stages::start("structure");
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

    /// How each constrained DOF was constrained.
    pub fn constraint_kinds(&self) -> Vec<(DofRef, ConstraintKind)> {
        self.map
            .constrained
            .iter()
            .map(|(g, k)| (self.map.dof_ref(*g), *k))
            .collect()
    }
}

#[cfg(test)]
mod tests;
