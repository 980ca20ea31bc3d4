use hymas_lab::*;
fn main() {
    let speed: f64 = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(0.75);
    let shoot = ShootConfig { defender_max_wheel_speed: speed, ..ShootConfig::default() };
    let arena = ShootArena::new(&hymas_sim::SimConfig::default(), &shoot).unwrap();
    println!("shot speed {:.3}", arena.shot_speed());
    let gap = GapPolicy::new(&arena);
    let policies: Vec<Box<dyn ShotPolicy>> = vec![Box::new(RandomPolicy), Box::new(CenterPolicy), Box::new(gap)];
    for p in &policies {
        let t0 = std::time::Instant::now();
        let r = run_trials(&arena, 1, Split::Evaluation, 2000, p.as_ref(), &|| {}).unwrap();
        println!("{} speed {speed}: {}/2000 in {:?}", p.name(), success_count(&r), t0.elapsed());
    }
}
