use hymas_lab::*;
use rand::RngExt;
fn main() {
    let speed: f64 = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(0.75);
    let shoot = ShootConfig {
        defender_max_wheel_speed: speed,
        ..ShootConfig::default()
    };
    let arena = ShootArena::new(&hymas_sim::SimConfig::default(), &shoot).unwrap();
    let t0 = std::time::Instant::now();
    let mut reasons = std::collections::BTreeMap::new();
    let mut ok = 0;
    let n = 1000;
    let mut dur = 0.0;
    for i in 0..n {
        let r = arena
            .run(
                1,
                Split::Collection,
                i,
                |v| {
                    let mut rng = stream(1, Split::Collection, i, Purpose::Policy);
                    rng.random_range(v.mouth.0..=v.mouth.1)
                },
                false,
            )
            .unwrap();
        ok += r.success as u32;
        dur += r.duration;
        *reasons.entry(r.reason.name()).or_insert(0) += 1;
    }
    println!(
        "speed {speed}: {ok}/{n} in {:?}; mean duration {:.2}; {reasons:?}",
        t0.elapsed(),
        dur / n as f64
    );
}
