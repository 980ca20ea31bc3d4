use hymas_lab::*;
fn main() {
    let shoot = ShootConfig { defender_max_wheel_speed: 0.01, defender_cone: 0.8, ..ShootConfig::default() };
    let arena = ShootArena::new(&hymas_sim::SimConfig::default(), &shoot).unwrap();
    let mut shown = 0;
    for i in 0..200 {
        let r = arena.run(1, Split::Collection, i, |_| 0.0, true).unwrap();
        if r.reason != Reason::Stopped { continue; }
        let tr = r.trace.unwrap();
        println!("{i}: dur {:.2} events {:?}", r.duration, r.events.unwrap());
        for f in tr.iter().step_by(6) { println!("  t {:.2} ball {:.3?} att {:.3?} d {:.3?}", f.time, f.ball, f.attacker, f.defenders); }
        shown += 1; if shown == 1 { break; }
    }
}
