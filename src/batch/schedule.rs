//! The order a batch's runs start in: the longest first, so that on a few threads no long
//! run starts last and leaves the others idle; results come back in input order.

use rayon::iter::{ParallelBridge, ParallelIterator};

/// `f(i, item)` for every item on the current rayon pool, handing out the items in decreasing
/// `cost` (ties in input order) to whichever thread is free, and the results in input order.
/// The first error ends the map with that error.
pub fn longest_first<T, R, E, F>(items: &[T], cost: impl Fn(&T) -> f64, f: F) -> Result<Vec<R>, E>
where
    T: Sync,
    R: Send,
    E: Send,
    F: Fn(usize, &T) -> Result<R, E> + Sync + Send,
{
    let mut order: Vec<usize> = (0..items.len()).collect();
    order.sort_by(|&a, &b| cost(&items[b]).total_cmp(&cost(&items[a])));
    let mut done: Vec<(usize, R)> =
        order.into_iter().par_bridge().map(|i| f(i, &items[i]).map(|r| (i, r))).collect::<Result<_, E>>()?;
    done.sort_by_key(|(i, _)| *i);
    Ok(done.into_iter().map(|(_, r)| r).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    #[test]
    fn results_come_in_input_order_and_the_longest_starts_first() {
        let costs = [1.0, 5.0, 3.0, 5.0];
        let started = Mutex::new(Vec::new());
        let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let out: Vec<usize> = pool
            .install(|| {
                longest_first(
                    &costs,
                    |c| *c,
                    |i, _| {
                        started.lock().unwrap().push(i);
                        Ok::<_, ()>(10 * i)
                    },
                )
            })
            .unwrap();
        assert_eq!(out, vec![0, 10, 20, 30]);
        assert_eq!(started.into_inner().unwrap(), vec![1, 3, 2, 0]);
    }

    #[test]
    fn an_error_ends_the_map() {
        let r = longest_first(&[1.0, 2.0], |c| *c, |i, _| if i == 0 { Err("bad") } else { Ok(i) });
        assert_eq!(r, Err("bad"));
    }
}
