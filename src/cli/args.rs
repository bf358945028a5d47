//! Shared argument parsing and JSON shaping for the subcommands.

use nalgebra::{Isometry3, Matrix6, SMatrix};
use vs6d_sim::robot::JointVector;

/// A comma-separated list of finite numbers (a `--q`, `--qd` or `--tau` value of any length;
/// the arm it is for checks the count). A type of its own, so that clap takes it as one value.
#[derive(Debug, Clone, PartialEq)]
pub struct NumberList(pub Vec<f64>);

/// Parse a [`NumberList`].
pub fn parse_number_list(text: &str) -> Result<NumberList, String> {
    text.split(',')
        .map(str::trim)
        .enumerate()
        .map(|(i, p)| {
            let x: f64 = p.parse().map_err(|_| format!("value {} ({p:?}) is not a number", i + 1))?;
            if !x.is_finite() {
                return Err(format!("value {} ({p:?}) is not finite", i + 1));
            }
            Ok(x)
        })
        .collect::<Result<Vec<_>, _>>()
        .map(NumberList)
}

/// A 4×4 homogeneous matrix as nested row arrays.
pub fn pose_rows(p: &Isometry3<f64>) -> Vec<Vec<f64>> {
    let m = p.to_homogeneous();
    (0..4).map(|r| (0..4).map(|c| m[(r, c)]).collect()).collect()
}

/// Any fixed-size matrix as nested row arrays.
pub fn matrix_rows<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> Vec<Vec<f64>> {
    (0..R).map(|r| (0..C).map(|c| m[(r, c)]).collect()).collect()
}

/// A 6×6 matrix as nested row arrays.
pub fn matrix6_rows(m: &Matrix6<f64>) -> Vec<Vec<f64>> {
    (0..6).map(|r| (0..6).map(|c| m[(r, c)]).collect()).collect()
}

/// A joint vector as a plain array.
pub fn vec6(v: &JointVector) -> Vec<f64> {
    v.iter().copied().collect()
}

/// The worker pool of a `-j N` option (default: all cores), and its size. Results never
/// depend on the size; only the wall time does.
pub fn thread_pool(jobs: Option<usize>) -> anyhow::Result<(rayon::ThreadPool, usize)> {
    let n = jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if n == 0 {
        anyhow::bail!("-j: needs at least one worker thread");
    }
    Ok((rayon::ThreadPoolBuilder::new().num_threads(n).build()?, n))
}
