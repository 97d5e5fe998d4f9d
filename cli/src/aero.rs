//! `wingdiv aero`: rigid aerodynamic results of one theory on a surface from a study file or
//! a deck.

use crate::output;
use anyhow::{Context, Result, anyhow};
use nalgebra::Vector3;
use serde_json::json;
use std::path::{Path, PathBuf};
use wingdiv_aero::input::SurfaceInput;
use wingdiv_aero::rigid::RigidResults;
use wingdiv_aero::{Flow, Lattice, Symmetry, registry};
use wingdiv_core::Frame;
use wingdiv_core::aerodata::AeroData;
use wingdiv_core::bulk::{Deck, ReadOptions};

/// Arguments of `wingdiv aero`.
#[derive(clap::Args, Debug)]
pub struct AeroArgs {
    /// A study file with a [surface] table (.toml), or a Nastran deck with CAERO1/CAERO4.
    pub surface: PathBuf,
    /// The aerodynamic model (see `wingdiv plugins`).
    #[arg(long, default_value = "vortex-lattice")]
    pub model: String,
    /// Mirror image about the XZ plane: none, sym or anti (a deck's AEROS/AERO SYMXZ by
    /// default).
    #[arg(long)]
    pub symmetry: Option<String>,
    /// Mach number (Prandtl-Glauert).
    #[arg(long, default_value_t = 0.0)]
    pub mach: f64,
    /// Model settings as a JSON object, e.g. '{"core_radius_fraction": 1e-6}'.
    #[arg(long, default_value = "{}")]
    pub settings: String,
    /// Write the results as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// Where the boxes come from: errors of the aero models about boxes are located in it (the
/// file, line and surface or panel card of each box they name).
enum Source {
    /// A study file's `[surface]` tables.
    Surface(Box<SurfaceInput>),
    /// A deck's CAERO panels.
    Deck(Box<AeroData>),
}

impl Source {
    /// `e` with the place of every box it names.
    fn locate(&self, e: wingdiv_aero::AeroError) -> wingdiv_aero::AeroError {
        match self {
            Source::Surface(input) => input.locate(e),
            Source::Deck(aero) => wingdiv_aero::deck::locate(aero, e),
        }
    }
}

/// The lattice (in its aerodynamic frame), that frame, the default symmetry, the
/// reference area of the modelled surfaces if the input gives one, and where the boxes are.
fn lattice(path: &Path) -> Result<(Lattice, Frame, Symmetry, Option<f64>, Source)> {
    let is_toml = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("toml"));
    if is_toml {
        let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        let input = SurfaceInput::parse(&text, &path.display().to_string())?;
        let lat = input.lattice().map_err(|e| input.locate(e))?;
        let s_ref = input.s_ref();
        return Ok((
            lat,
            Frame::basic(),
            Symmetry::None,
            s_ref,
            Source::Surface(Box::new(input)),
        ));
    }
    let deck = Deck::read(path).map_err(|e| anyhow!("{e}"))?;
    let l = deck.into_model(ReadOptions::default()).map_err(|e| anyhow!("{e}"))?;
    let geometry = l.model.geometry()?;
    let aero = AeroData::from_model(&l.model)?;
    let frame = wingdiv_aero::deck::aero_frame(&aero, &geometry)?;
    let sym = match aero
        .aeros
        .as_ref()
        .map(|a| a.symxz)
        .or(aero.aero.as_ref().map(|a| a.symxz))
    {
        Some(wingdiv_core::aerodata::Symmetry::Symmetric) => Symmetry::Sym,
        Some(wingdiv_core::aerodata::Symmetry::Antisymmetric) => Symmetry::Anti,
        _ => Symmetry::None,
    };
    // Nastran's REFS is the area of the modelled half (doubled in `run` with a sym image).
    let s_ref = aero.aeros.as_ref().map(|a| a.refs).filter(|s| *s > 0.0);
    let lat = wingdiv_aero::deck::lattice_from_aerodata(&aero, &geometry)
        .map_err(|e| wingdiv_aero::deck::locate(&aero, e))?;
    if lat.is_empty() {
        anyhow::bail!("{}: no CAERO1 or CAERO4 panel", path.display());
    }
    Ok((lat, frame, sym, s_ref, Source::Deck(Box::new(aero))))
}

/// Run the command.
pub fn run(a: &AeroArgs) -> Result<()> {
    let (lat, frame, default_sym, half_ref, source) = lattice(&a.surface)?;
    let symmetry = match &a.symmetry {
        Some(s) => Symmetry::parse(s)?,
        None => default_sym,
    };
    // A given reference area is that of the modelled surfaces; the contract's s_ref divides
    // the image-included lift, so it doubles with a symmetric image.
    let s_ref = half_ref.map(|s| if symmetry == Symmetry::Sym { 2.0 * s } else { s });
    let flow = Flow {
        mach: a.mach,
        symmetry,
        ground_z: None,
    };
    let settings: serde_json::Value =
        serde_json::from_str(&a.settings).with_context(|| format!("--settings '{}' is not JSON", a.settings))?;
    let model = registry::build(&a.model, &settings)?;
    let q = model.force_matrix(&lat, &flow).map_err(|e| source.locate(e))?;
    let r = RigidResults::new(&lat, &q, &flow, s_ref);
    let cp = frame.to_basic_point(&Vector3::new(
        r.x_cp,
        r.y_cp,
        lat.boxes.first().map_or(0.0, |b| b.force_point().z),
    ));
    let strips: Vec<_> = r
        .strips
        .iter()
        .map(|s| {
            let y = frame.to_basic_point(&Vector3::new(0.0, s.y, 0.0)).y;
            json!({"y": y, "clc": s.clc, "chord": s.chord})
        })
        .collect();
    let num = |v: f64| {
        if v.is_finite() {
            json!(v)
        } else {
            serde_json::Value::Null
        }
    };
    let out = json!({
        "model": a.model,
        "symmetry": symmetry.name(),
        "mach": a.mach,
        "boxes": lat.len(),
        "s_ref": r.s_ref,
        "cl_alpha": num(r.cl_alpha),
        "x_cp": num(cp.x),
        "y_cp": num(cp.y),
        "strips": strips,
    });
    match &a.json {
        Some(p) => output::write_atomic(p, &serde_json::to_string_pretty(&out)?),
        None => {
            println!(
                "{} on {} ({} boxes), symmetry {}, Mach {}",
                a.model,
                a.surface.display(),
                lat.len(),
                symmetry.name(),
                a.mach
            );
            println!(
                "  s_ref {:.6}  CL_alpha {:.6} per rad  centre of pressure ({:.4}, {:.4})",
                r.s_ref, r.cl_alpha, cp.x, cp.y
            );
            println!("  {:>12} {:>14} {:>12}", "y", "cl*c per rad", "chord");
            for s in &r.strips {
                println!(
                    "  {:>12.4} {:>14.6} {:>12.4}",
                    frame.to_basic_point(&Vector3::new(0.0, s.y, 0.0)).y,
                    s.clc,
                    s.chord
                );
            }
            Ok(())
        }
    }
}
