//! `run` of a kinematic scenario (`[plant] kind = "kinematic"`, a free-flying camera): each
//! law × variant in parallel, the same summary.json and recordings as `vs6d-sim run`, and each
//! run's samples as arrays: `marker_in_camera` (cMo, x y z qx qy qz qw) and `camera_twist` at
//! every law tick, which a comparison with ViSP reads row by row.

use std::path::{Path, PathBuf};

use pyo3::prelude::*;
use rayon::prelude::*;
use vs6d_sim::kinematic::{
    encode_kinematic, load_kinematic, recording_metadata, simulate_kinematic, KinematicRun, KinematicSummary,
};
use vs6d_sim::laws::registry;
use vs6d_sim::provenance::git_revision;
use vs6d_sim::record::write_atomically;
use vs6d_sim::sim::run_stem;

use crate::arrays::{f64_bytes, pixels};
use crate::errors::{argument, to_py};
use crate::run::thread_pool;

/// A run's arrays, by name (values row-major, shape).
fn arrays(run: &KinematicRun) -> Vec<(&'static str, Vec<f64>, Vec<usize>)> {
    let n = run.samples.len();
    let pose = |p: &nalgebra::Isometry3<f64>| {
        let (t, q) = (p.translation.vector, p.rotation);
        [t.x, t.y, t.z, q.i, q.j, q.k, q.w]
    };
    let dim = run.samples.first().map_or(0, |s| s.s.len());
    let flat = |f: &dyn Fn(&vs6d_sim::kinematic::KinematicSample) -> Vec<f64>| -> Vec<f64> {
        run.samples.iter().flat_map(f).collect()
    };
    vec![
        ("t", flat(&|s| vec![s.t]), vec![n]),
        ("left_px", flat(&|s| pixels(&s.left_px).to_vec()), vec![n, 4, 2]),
        ("right_px", flat(&|s| pixels(&s.right_px).to_vec()), vec![n, 4, 2]),
        ("s", flat(&|s| s.s.iter().copied().collect()), vec![n, dim]),
        ("e", flat(&|s| s.e.iter().copied().collect()), vec![n, dim]),
        ("marker_in_camera", flat(&|s| pose(&s.camera_from_marker).to_vec()), vec![n, 7]),
        ("camera_twist", flat(&|s| s.camera_twist.iter().copied().collect()), vec![n, 6]),
        ("saturation", flat(&|s| vec![s.saturation]), vec![n]),
        ("pixel_error_px", flat(&|s| vec![s.pixel_error_px]), vec![n]),
        ("body_pose", flat(&|s| pose(&s.world_from_body).to_vec()), vec![n, 7]),
    ]
}

/// Run the kinematic scenario `text` (standing for `path`): (summary.json text, one dict of
/// arrays per run).
pub fn run(
    py: Python<'_>,
    path: &Path,
    text: &str,
    laws: Option<Vec<String>>,
    out: Option<PathBuf>,
    jobs: Option<usize>,
    extra_laws: bool,
) -> PyResult<Py<PyAny>> {
    if extra_laws {
        return Err(argument("extra_laws", "a kinematic scenario runs the registered laws only (for now)"));
    }
    let mut spec = load_kinematic(path, text).map_err(to_py)?;
    if let Some(laws) = laws {
        spec.laws = laws;
        spec.check().map_err(|(field, reason)| argument("laws", format!("{field}: {reason}")))?;
    }
    let (pool, _) = thread_pool(jobs)?;
    let plan = spec.law_runs();
    let runs: Vec<KinematicRun> = py.detach(|| {
        pool.install(|| {
            plan.par_iter()
                .map(|(law, variant, settings)| {
                    simulate_kinematic(&spec, registry::build_known(law, settings).expect("checked"), variant)
                })
                .collect()
        })
    });
    let json = KinematicSummary::of(&spec, &runs).to_json().map_err(|e| argument("summary", e))?;
    if let Some(dir) = &out {
        std::fs::create_dir_all(dir).map_err(|e| argument("out", format!("{}: {e}", dir.display())))?;
        let meta = recording_metadata(&spec.name, text, &git_revision());
        for r in &runs {
            let file = dir.join(format!("{}.mcap", run_stem(&r.law, &r.variant)));
            let bytes = encode_kinematic(r, meta.clone()).map_err(to_py)?;
            write_atomically(&file, &bytes)
                .map_err(|e| argument("out", format!("{}: {e}", file.display())))?;
        }
        let file = dir.join("summary.json");
        write_atomically(&file, json.as_bytes())
            .map_err(|e| argument("out", format!("{}: {e}", file.display())))?;
    }
    let list = pyo3::types::PyList::empty(py);
    for r in &runs {
        let d = pyo3::types::PyDict::new(py);
        d.set_item("law", &r.law)?;
        d.set_item("variant", &r.variant)?;
        for (name, values, shape) in arrays(r) {
            d.set_item(name, (pyo3::types::PyByteArray::new(py, &f64_bytes(&values)), shape))?;
        }
        list.append(d)?;
    }
    Ok((json, list).into_pyobject(py)?.into_any().unbind())
}
