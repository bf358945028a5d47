//! The runs of a sweep: for each sample, every law × variant built from the base scenario's
//! plan with the sample's poses, run until decided, and summed up as one CSV row each.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering as AtomicOrdering};
use std::sync::mpsc;

use rayon::prelude::*;

use super::sample::{draw, PoseWorld, SamplePoses, Undrawn};
use super::spec::SweepFile;
use super::table::CsvRow;
use super::variant::{variants, Variant};
use crate::error::Result;
use crate::scenario::{model_rig, solve};
use crate::scenario::{CameraErrorSpec, CameraModelVariant};
use crate::sim::metrics::{evaluate, Metrics};
use crate::sim::plan;
use crate::sim::{simulate, EarlyStop, Goal, RunSetup, Trajectory};
use crate::vision::{observe, PixelNoise};

/// A run kept for recording: its file stem, set-up and trajectory.
pub struct Kept {
    /// `sample-<i>-<law>-<variant>`.
    pub name: String,
    /// The run.
    pub setup: RunSetup,
    /// What it did.
    pub trajectory: Trajectory,
}

/// One sample's rows, each with its run when kept; or the sample no draw could make.
type SampleRuns = std::result::Result<Vec<(CsvRow, Option<Kept>)>, Undrawn>;

/// What a block of samples gave.
pub struct Ran {
    /// Every row, in order: sample, law, variant.
    pub rows: Vec<CsvRow>,
    /// The runs `keep` selected, with their trajectories.
    pub kept: Vec<Kept>,
    /// The samples no draw could make (no rows), in index order.
    pub undrawn: Vec<Undrawn>,
}

/// The base scenario, solved once: the template run of each law and the pose world.
pub struct Prepared {
    /// The sweep.
    pub sweep: SweepFile,
    /// One nominal template run per law, in the base's law order.
    pub templates: Vec<RunSetup>,
    solved: crate::scenario::Solved,
}

impl Prepared {
    /// Solve the base scenario and plan its nominal runs.
    pub fn new(sweep: SweepFile) -> Result<Prepared> {
        let solved = solve(&sweep.base)?;
        let mut templates: Vec<RunSetup> = Vec::new();
        for r in plan(&sweep.base, &solved)? {
            if !templates.iter().any(|t| t.law == r.law) {
                templates.push(r);
            }
        }
        Ok(Prepared { sweep, templates, solved })
    }

    /// Draw sample `index` ([`Undrawn`] when no pair meets the sampler's conditions).
    pub fn sample(&self, index: usize) -> std::result::Result<SamplePoses, Undrawn> {
        let initial = self.solved.endpoint("initial").expect("solve gives an initial endpoint");
        let world = PoseWorld {
            model: &self.solved.model,
            rig: &self.solved.rig,
            marker: &self.solved.marker,
            branch: self.sweep.base.spec.robot.ik_branch,
            reference: initial.q,
            orientation: initial.base_from_marker.rotation,
        };
        draw(&world, &self.sweep.spec.poses, self.sweep.spec.seed, index)
    }

    /// The run of `template`'s law on a sample under a variant.
    pub fn setup(&self, template: &RunSetup, s: &SamplePoses, v: &Variant) -> RunSetup {
        let mut r = template.clone();
        let obs = observe(&r.true_rig, &r.marker, &s.goal.0, &mut PixelNoise::none());
        r.variant = v.name();
        r.q0 = s.start.1;
        r.goals = vec![Goal {
            from_t: 0.0,
            name: "desired".into(),
            base_from_marker: s.goal.0,
            left_px: obs.left.map(|p| p.expect("the sampler checked visibility")),
            right_px: obs.right.map(|p| p.expect("the sampler checked visibility")),
        }];
        if v.camera_error_scale != 1.0 {
            let error = CameraErrorSpec {
                focal_scale: v.camera_error_scale,
                extrinsic_scale: v.camera_error_scale,
                variants: vec![CameraModelVariant::Consistent],
            };
            r.model_rig = model_rig(&r.true_rig, Some(&error), CameraModelVariant::Consistent);
        }
        r.noise.sigma_px = v.noise_px;
        r.noise.seed = s.seed;
        if let Some(l) = v.lambda_m {
            r.law_settings.virtual_cameras.lambda_m = l;
        }
        if let Some(d) = v.latency_s {
            r.timing.latency_s = d;
        }
        let c = &self.sweep.base.spec.convergence;
        r.early_stop = Some(EarlyStop {
            tolerance_px: c.tolerance_px,
            settle_s: c.settle_s,
            still_rad_s: c.still_rad_s,
            local_minimum_command_ratio: c.local_minimum_command_ratio,
            local_minimum_decay_per_s: c.local_minimum_decay_per_s,
            limit_margin_rad: self.sweep.spec.poses.joint_margin_rad,
        });
        r
    }

    /// The image size metrics judge borders against.
    pub fn image_size(&self) -> [f64; 2] {
        self.solved.rig.common_image_size_px()
    }

    /// One sample's rows (sorted: law, variant), each with its run when `keep` selects it;
    /// or the sample no draw could make.
    fn run_sample(
        &self,
        i: usize,
        variants: &[Variant],
        keep: &(dyn Fn(&Metrics) -> bool + Sync),
    ) -> Result<SampleRuns> {
        let s = match self.sample(i) {
            Ok(s) => s,
            Err(undrawn) => return Ok(Err(undrawn)),
        };
        let [w, h] = self.image_size();
        let mut out = Vec::new();
        for t in &self.templates {
            for v in variants {
                let setup = self.setup(t, &s, v);
                let traj = simulate(&setup)?;
                let m = evaluate(&traj, &self.sweep.base.spec.convergence, w, h);
                let row = CsvRow::new(&s, &setup.law, v, &m);
                let name = format!("sample-{i}-{}-{}", setup.law, setup.variant);
                out.push((row, keep(&m).then_some(Kept { name, setup, trajectory: traj })));
            }
        }
        out.sort_by(|a, b| CsvRow::order(&a.0, &b.0));
        Ok(Ok(out))
    }

    /// Every row of the samples `indices` (in order: sample, law, variant), the
    /// trajectories of the runs `keep` selects (for recording failures), and the samples that
    /// could not be drawn.
    pub fn run_samples(
        &self,
        indices: &[usize],
        keep: &(dyn Fn(&Metrics) -> bool + Sync),
        progress: &(dyn Fn() + Sync),
    ) -> Result<Ran> {
        let variants = variants(&self.sweep);
        let per_sample: Vec<Result<SampleRuns>> = indices
            .par_iter()
            .map(|&i| {
                let r = self.run_sample(i, &variants, keep);
                progress();
                r
            })
            .collect();
        let mut ran = Ran { rows: Vec::new(), kept: Vec::new(), undrawn: Vec::new() };
        for r in per_sample {
            ran.add(r?);
        }
        ran.rows.sort_by(CsvRow::order);
        Ok(ran)
    }

    /// Run the samples `indices` on `pool`'s threads and hand each one's [`Ran`] to `each`
    /// on the calling thread, in the order of `indices`, as soon as it and every sample
    /// before it are done: what a checkpoint appends. Workers take the samples in order, so
    /// at most about one sample per thread waits for an earlier one. The first error, of a
    /// run or of `each`, stops the workers after their current sample and is returned.
    pub fn run_in_order(
        &self,
        pool: &rayon::ThreadPool,
        indices: &[usize],
        keep: &(dyn Fn(&Metrics) -> bool + Sync),
        each: &mut dyn FnMut(usize, Ran) -> Result<()>,
    ) -> Result<()> {
        let variants = variants(&self.sweep);
        let next = AtomicUsize::new(0);
        let stop = AtomicBool::new(false);
        let (tx, rx) = mpsc::channel::<(usize, Result<SampleRuns>)>();
        std::thread::scope(|scope| {
            // The pool's threads only simulate; the calling thread appends, so a pool of one
            // thread cannot wait on itself.
            let (next, stop, variants) = (&next, &stop, &variants);
            scope.spawn(move || {
                pool.scope(|workers| {
                    for _ in 0..pool.current_num_threads() {
                        let tx = tx.clone();
                        workers.spawn(move |_| loop {
                            let k = next.fetch_add(1, AtomicOrdering::Relaxed);
                            if k >= indices.len() || stop.load(AtomicOrdering::Relaxed) {
                                break;
                            }
                            let r = self.run_sample(indices[k], variants, keep);
                            if tx.send((k, r)).is_err() {
                                break;
                            }
                        });
                    }
                });
            });
            let mut waiting = BTreeMap::new();
            let mut want = 0;
            let result = (|| {
                for (k, r) in rx.iter() {
                    waiting.insert(k, r);
                    while let Some(r) = waiting.remove(&want) {
                        let mut ran = Ran { rows: Vec::new(), kept: Vec::new(), undrawn: Vec::new() };
                        ran.add(r?);
                        each(indices[want], ran)?;
                        want += 1;
                    }
                }
                Ok(())
            })();
            if result.is_err() {
                stop.store(true, AtomicOrdering::Relaxed);
            }
            result
        })
    }
}

impl Ran {
    fn add(&mut self, runs: SampleRuns) {
        match runs {
            Ok(runs) => {
                for (row, k) in runs {
                    self.rows.push(row);
                    self.kept.extend(k);
                }
            }
            Err(u) => self.undrawn.push(u),
        }
    }
}
