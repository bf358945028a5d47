//! For samples of a sweep file: the rotation from start to goal as θu (the short way, as
//! PBVS takes it) and as G6DVS's half-turn rule takes it (`laws::g6dvs::geodesic_error`, in
//! the true marker poses), and whether the rule turns the long way.
//!
//!     cargo run --release --example half_turn_band -- scenarios/sweeps/rotation_group_g6dvs.toml 323 1186

use std::path::Path;

use vs6d_sim::laws::{geodesic_error, HALF_TURN_BAND_RAD};
use vs6d_sim::sweep::load_sweep;
use vs6d_sim::sweep::Prepared;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let sweep = load_sweep(Path::new(
        args.first().map_or("scenarios/sweeps/rotation_group_g6dvs.toml", String::as_str),
    ))?;
    let prepared = Prepared::new(sweep)?;
    for i in args.iter().skip(1) {
        let i: usize = i.parse()?;
        let Ok(s) = prepared.sample(i) else {
            println!("sample {i}: not drawn");
            continue;
        };
        let (start, goal) = (s.start.0.rotation, s.goal.0.rotation);
        let r_e = start * goal.inverse();
        let short = r_e.scaled_axis();
        let d = goal.to_rotation_matrix().into_inner();
        let refs = [d.column(2).into_owned(), d.column(0).into_owned(), d.column(1).into_owned()];
        let rule = geodesic_error(&r_e, &refs, HALF_TURN_BAND_RAD);
        println!(
            "sample {i} ({}): short way {:.2}°, G6DVS's rule {:.2}° ({}), axis · goal normal {:.3}",
            s.axis_class.as_str(),
            short.norm().to_degrees(),
            rule.norm().to_degrees(),
            if (rule - short).norm() < 1e-12 { "the same" } else { "the long way" },
            short.normalize().dot(&refs[0])
        );
    }
    Ok(())
}
