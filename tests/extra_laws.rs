//! A law from outside the registry runs by name through `batch::run_with` exactly as the
//! registered law it copies, and an observer that asks to stop ends the batch with
//! `Error::Interrupted` (the Python binding's hooks, tested without Python).

use vs6d_sim::batch::{self, Batch, Observer};
use vs6d_sim::laws::registry::{self, LawSettings};
use vs6d_sim::laws::ExtraLaws;
use vs6d_sim::scenario::load;
use vs6d_sim::Error;

fn short_test1() -> vs6d_sim::scenario::Scenario {
    let mut s = load(std::path::Path::new("scenarios/test1_large_motion.toml")).unwrap();
    s.spec.duration_s = 2.0;
    s
}

#[test]
fn an_extra_law_runs_as_the_registered_law_it_copies() {
    let scenario = short_test1();
    let mut extra = ExtraLaws::new();
    extra.add("my_ibvs", registry::build("ibvs", &LawSettings::default()).unwrap()).unwrap();
    let laws = ["ibvs".to_string(), "my_ibvs".to_string()];
    let planned = Batch::plan_selected(&scenario, Some(&laws)).unwrap();
    let summary = batch::run_with(&planned, &(), &extra).unwrap();
    let (a, b) = (&summary.runs[0], &summary.runs[1]);
    assert_eq!((a.law.as_str(), b.law.as_str()), ("ibvs", "my_ibvs"));
    assert_eq!(a.metrics, b.metrics);
    // Without it, the name is unknown and the run cannot start.
    let without = batch::run(&planned, &()).unwrap();
    assert!(
        without.runs[1].metrics.reason.contains("unknown law \"my_ibvs\""),
        "{}",
        without.runs[1].metrics.reason
    );
}

struct StopAfter(std::sync::atomic::AtomicUsize);

impl Observer for StopAfter {
    fn progress(&self, _index: usize, _t: f64) {
        self.0.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    }
    fn cancelled(&self) -> bool {
        self.0.load(std::sync::atomic::Ordering::Relaxed) >= 2
    }
}

#[test]
fn a_cancelled_batch_ends_interrupted_mid_run() {
    let scenario = short_test1();
    let planned = Batch::plan(&scenario).unwrap();
    let stop = StopAfter(0.into());
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let result = pool.install(|| batch::run(&planned, &stop));
    assert!(matches!(result, Err(Error::Interrupted)), "{:?}", result.map(|s| s.runs.len()));
    // Two progress ticks (0 s and 0.5 s) of the first run, then the stop: mid-run.
    assert_eq!(stop.0.load(std::sync::atomic::Ordering::Relaxed), 2);
}
